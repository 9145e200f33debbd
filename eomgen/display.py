"""How engine objects show themselves: ``print(H)`` and Jupyter's ``_repr_html_``.

The model, derivation, linear and numeric layers know nothing of printing
(the layering contract). Their ``__str__`` and ``_repr_html_`` call
:func:`text` and :func:`html` here, which load the presentation layer by name
when an object is first shown and render its document there
(:func:`eomgen.present.to_text`, :func:`eomgen.present.html.to_html`). So
``print(eg.problem("4.9"))`` reads like ``eomgen derive --format text`` and a
notebook shows the typeset object, while ``import eomgen`` stays cheap.

Examples
--------
>>> import eomgen as eg
>>> car = eg.System("car", (eg.Mass("m", at="z"), eg.Spring("k", between=("z", eg.GROUND))))
>>> print(text(eg.derive(car).eom))
m*z'' + k*z = 0
"""

from __future__ import annotations

import importlib

__all__ = ["Shown", "html", "text"]

#: The presentation modules, loaded on first use (a plug-in point, not an import).
_TEXT, _HTML = "eomgen.present.text", "eomgen.present.html"


def text(obj: object) -> str:
    """Return ``obj`` as plain text (the ``--format text`` rendering), without the final newline.

    Examples
    --------
    >>> import eomgen as eg
    >>> text(eg.problem("sdof")).splitlines()[0]
    'Mass-spring-damper (SDOF)'
    """
    return importlib.import_module(_TEXT).to_text(obj).rstrip("\n")


def html(obj: object) -> str:
    """Return ``obj`` as an HTML fragment with MathML (what Jupyter shows).

    Examples
    --------
    >>> import eomgen as eg
    >>> html(eg.problem("sdof")).startswith('<div class="eomgen">')
    True
    """
    return importlib.import_module(_HTML).to_html(obj)


class Shown:
    """A base for the engine's values: ``print(obj)`` and Jupyter render them as documents.

    ``__str__`` is :func:`text` and ``_repr_html_`` is :func:`html`; it holds no
    state (``__slots__ = ()``), so frozen, slotted dataclasses keep their layout.

    Examples
    --------
    >>> import eomgen as eg
    >>> isinstance(eg.problem("sdof"), Shown), str(eg.problem("sdof")).splitlines()[0]
    (True, 'Mass-spring-damper (SDOF)')
    """

    __slots__ = ()

    def __str__(self) -> str:
        """The plain-text rendering (``eomgen ... --format text``)."""
        return text(self)

    def _repr_html_(self) -> str:
        """HTML with MathML for Jupyter."""
        return html(self)
