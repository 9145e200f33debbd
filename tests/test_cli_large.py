"""Large models through the CLI: the budget of dense steps, the sparse modes, bode --at.

The expected numbers are computed here from the same network stamped by hand
(scipy.linalg on its dense M, C, K), or by the other route of eomgen (the exact
transfer function of a small model).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import scipy.linalg as sl

from eomgen.cli import main

K, M, C = 100.0, 1.0, 0.5


def network_text(masses: int) -> str:
    """Masses on springs to the ground and to a mass picked by a stride; dampers on every third."""
    parts = [
        '[system]\nname = "network"\n\n[parameters]\nm = "1 kg"\nk = "100 N/m"\nc = "0.5 N*s/m"\n',
        '[[elements]]\nkind = "force"\nname = "F"\nat = "x0"\n',
    ]
    for i in range(masses):
        parts.append(f'[[elements]]\nkind = "mass"\nname = "m{i}"\nm = "m"\nat = "x{i}"\n')
        parts.append(
            f'[[elements]]\nkind = "spring"\nname = "g{i}"\nk = "k"\nbetween = ["x{i}", "ground"]\n'
        )
        other = (i * 37 + 1) % masses
        if other != i:
            parts.append(
                f'[[elements]]\nkind = "spring"\nname = "k{i}"\nk = "k"\n'
                f'between = ["x{i}", "x{other}"]\n'
            )
        if i % 3 == 0:
            parts.append(
                f'[[elements]]\nkind = "damper"\nname = "d{i}"\nc = "c"\n'
                f'between = ["x{i}", "ground"]\n'
            )
    return "\n".join(parts)


def network_matrices(masses: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    Km = np.diag(np.full(masses, K))
    for i in range(masses):
        o = (i * 37 + 1) % masses
        if o != i:
            Km[i, i] += K
            Km[o, o] += K
            Km[i, o] -= K
            Km[o, i] -= K
    Cm = np.diag([C if i % 3 == 0 else 0.0 for i in range(masses)])
    return M * np.eye(masses), Cm, Km


@pytest.fixture(scope="module")
def net(tmp_path_factory):
    path = tmp_path_factory.mktemp("large") / "network.toml"
    path.write_text(network_text(45))
    return str(path)


def run(capsys, *argv):
    code = main([*argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_analyze_modes_against_dense_scipy(capsys, net):
    code, out, err = run(capsys, "analyze", net, "--modes", "6", "--output", "x0", "--json")
    assert code == 0, err
    data = json.loads(out)
    Mm, Cm, Km = network_matrices(45)
    w = np.sqrt(sl.eigh(Km, Mm, eigvals_only=True)[:6])
    np.testing.assert_allclose([m["omega_n"] for m in data["modes"]], w, rtol=1e-10)
    n = 45
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Km, -Cm]])
    exact = sl.eigvals(A)
    upper = [
        complex(p["pole"]["re"], p["pole"]["im"]) for p in data["poles"] if p["conjugate_pair"]
    ]
    assert upper
    for p in upper:
        assert np.min(np.abs(exact - p)) / abs(p) < 1e-8
    (tf,) = data["transfer_functions"]
    assert tf["dc_gain"] == pytest.approx(np.linalg.solve(Km, np.eye(n)[0])[0], rel=1e-12)
    assert data["route"] == "sparse lowest modes"


def test_analyze_beyond_the_budget_takes_the_modes_route(capsys, net, monkeypatch):
    monkeypatch.setenv("EOMGEN_DENSE_FLOPS", "1e6")
    code, out, err = run(capsys, "analyze", net, "--output", "x3")
    assert code == 0, err
    assert "The 20 lowest undamped natural frequencies" in out
    assert "x3/F" in out
    assert "DC gains" in out


def test_step_beyond_the_budget_is_one_line(capsys, net, monkeypatch):
    monkeypatch.setenv("EOMGEN_DENSE_MEMORY", "100k")
    code, out, err = run(capsys, "step", net, "--input", "F", "--output", "x0")
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1
    assert "step: 'network' has 90 states" in err
    assert "--modes" in err
    assert "EOMGEN_DENSE_MEMORY" in err


def test_bode_beyond_the_budget_names_at(capsys, net, monkeypatch):
    monkeypatch.setenv("EOMGEN_DENSE_FLOPS", "1e6")
    code, _, err = run(capsys, "bode", net, "--input", "F", "--output", "x0")
    assert code == 2
    assert "bode: 'network' has 90 states" in err
    assert "--at" in err


def test_bode_at_matches_a_dense_solve(capsys, net):
    code, out, err = run(
        capsys, "bode", net, "--input", "F", "--output", "x0", "--at", "0,3,9.5", "--json"
    )
    assert code == 0, err
    data = json.loads(out)
    Mm, Cm, Km = network_matrices(45)
    for point, w in zip(data["points"], (0.0, 3.0, 9.5), strict=True):
        h = np.linalg.solve(Km + 1j * w * Cm - w * w * Mm, np.eye(45)[0])[0]
        assert complex(point["re"], point["im"]) == pytest.approx(h, rel=1e-10)


def test_bode_at_agrees_with_the_exact_route_on_a_small_model(capsys, tmp_path):
    """Two routes: the sparse solve of Z(jω) and the exact transfer function (poles, zeros)."""
    path = tmp_path / "small.toml"
    path.write_text(network_text(7))
    code, out, _ = run(
        capsys,
        "bode",
        str(path),
        "--input",
        "F",
        "--output",
        "velocity(x2)",
        "--at",
        "0.5,12",
        "--json",
    )
    assert code == 0
    sparse = json.loads(out)["points"]
    import eomgen as eg
    from eomgen.cli.numeric import _bound_transfer

    system = eg.load(str(path))
    lin = eg.linearize(eg.derive(system).eom)
    H = _bound_transfer(lin, "F", "velocity(x2)", system.values())
    exact = H.evaluate(np.array([0.5j, 12j]))
    got = [complex(p["re"], p["im"]) for p in sparse]
    np.testing.assert_allclose(got, exact, rtol=1e-9)


@pytest.mark.parametrize("bad", ["0", "-3", "two", "1e9"])
def test_modes_option_refuses_nonsense(capsys, net, bad):
    code, _, err = run(capsys, "analyze", net, "--modes", bad)
    assert code == 2
    assert "--modes" in err
    assert err.count("\n") == 1


@pytest.mark.parametrize("bad", ["x", "-1", "nan", "inf", ""])
def test_at_option_refuses_nonsense(capsys, net, bad):
    code, _, err = run(capsys, "bode", net, "--at", bad)
    assert code == 2
    assert "--at" in err
    assert err.count("\n") == 1


def test_path_test_tells_a_chain_from_a_ring_beside_a_node():
    import scipy.sparse as sps

    from eomgen.cli.numeric import _is_path

    class Model:
        def __init__(self, K):
            self.K = sps.csr_matrix(K)
            self.C = sps.csr_matrix(K.shape)
            self.M = sps.eye(K.shape[0], format="csr")
            self.coordinates = K.shape[0]

    chain = 2 * np.eye(4) - np.eye(4, k=1) - np.eye(4, k=-1)
    ring = np.zeros((4, 4))
    ring[:3, :3] = 3 * np.eye(3) - 1
    ring[3, 3] = 1.0
    assert _is_path(Model(chain))
    assert not _is_path(Model(ring))  # 3 edges for 4 nodes, but a ring and a lone node
