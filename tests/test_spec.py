"""Tests of codegen.spec: shipped specs, derived quantities, and one problem per bad spec."""

import copy
import json
import subprocess
import sys

import numpy as np
import pytest

from codegen import spec as S
from codegen.spec import DOF_NAMES, SpecError, load_spec, parse_spec


# Wu (2018) thruster configuration matrix as printed (rows X Y Z K M N, columns T1..T8).
WU2018_B = np.array([
    [.707, .707, -.707, -.707, 0, 0, 0, 0],
    [-.707, .707, -.707, .707, 0, 0, 0, 0],
    [0, 0, 0, 0, -1, 1, 1, -1],
    [.06, -.06, .06, -.06, -.218, -.218, .218, .218],
    [.06, .06, -.06, -.06, .12, -.12, .12, -.12],
    [-.1888, .1888, .1888, -.1888, 0, 0, 0, 0],
])


@pytest.fixture(scope="module")
def default_spec():
    return load_spec()


@pytest.fixture()
def default_data(default_spec):
    """A fresh deep copy of the default spec's parsed data, safe to mutate."""
    return copy.deepcopy(default_spec.data)


def problems_of(data):
    with pytest.raises(SpecError) as info:
        parse_spec(data)
    return info.value.problems


def skew(r):
    return np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])


# ------------------------------------------------------------------------------------------
# Shipped specs


def test_shipped_vehicles_listed():
    assert S.shipped_vehicles() == ["bluerov2", "bluerov2_heavy", "bluerov2_heavy_wu2018"]
    assert S.DEFAULT_VEHICLE in S.shipped_vehicles()


@pytest.mark.parametrize("name", ["bluerov2", "bluerov2_heavy", "bluerov2_heavy_wu2018"])
def test_shipped_spec_loads(name):
    spec = load_spec(name)
    assert spec.name == name
    assert spec.path == S.resolve(name) and spec.path.is_file()
    assert spec.sources and all(spec.sources)
    np.testing.assert_allclose(spec.M_RB, spec.M_RB.T, atol=0)
    assert np.all(np.linalg.eigvalsh(spec.M) > 0)
    assert spec.B_alloc.shape == (6, len(spec.thrusters))
    for t in spec.thrusters:
        assert abs(np.linalg.norm(t.direction) - 1) < 1e-12
        lo, hi = t.model.thrust_range
        assert lo <= t.thrust_min < 0 < t.thrust_max <= hi
    rows = spec.B_alloc[list(spec.controlled_dofs)]
    assert np.linalg.matrix_rank(rows) == len(spec.controlled_dofs)
    assert name in S.summary(spec)


def test_default_is_bluerov2_heavy(default_spec):
    assert default_spec.name == "bluerov2_heavy"
    assert default_spec.controlled_dofs == (0, 1, 2, 3, 4, 5)
    assert len(default_spec.thrusters) == 8
    np.testing.assert_array_equal(default_spec.allocation_weights, np.ones(8))


def test_default_restoring_forces(default_spec):
    assert default_spec.W == pytest.approx(132.57, abs=1e-9)
    assert default_spec.B == pytest.approx(131.588, abs=1e-9)
    assert round(default_spec.B, 2) == 131.59


def test_default_mass_matrix(default_spec):
    expected = np.diag([13.5] * 3 + [0.26, 0.23, 0.37]) + np.diag(
        [6.36, 7.12, 18.68, 0.189, 0.135, 0.222])
    np.testing.assert_allclose(default_spec.M, expected, atol=1e-15)
    assert default_spec.M_A_diagonal and default_spec.D_L_diagonal


def test_t200_curve(default_spec):
    model = default_spec.thrusters[0].model
    assert model.kind == "polynomial" and model.K is None
    assert model.thrust(1.0) == pytest.approx(30.4, abs=1e-9)
    assert model.thrust(0.0) == 0.0
    n = np.linspace(-0.97, 0.97, 11)
    f = model.thrust(n)
    assert isinstance(f, np.ndarray) and np.all(np.diff(f) > 0)
    np.testing.assert_allclose(f, -model.thrust(-n))       # odd curve
    assert (model.n_min, model.n_max) == (-0.97, 0.97)


def test_quadratic_model():
    model = load_spec("bluerov2").thrusters[0].model
    assert (model.kind, model.K) == ("quadratic", 40.0)
    assert model.thrust(-0.5) == pytest.approx(-10.0)
    assert model.thrust_range == (-40.0, 40.0)


def test_default_horizontal_thrusters_full_rank_surge_sway_yaw(default_spec):
    B = default_spec.B_alloc[np.ix_([0, 1, 5], [0, 1, 2, 3])]
    s = np.linalg.svd(B, compute_uv=False)
    assert np.linalg.matrix_rank(B) == 3
    assert s[0] / s[-1] < 10


def test_wu2018_allocation_reproduces_published_matrix():
    spec = load_spec("bluerov2_heavy_wu2018")
    np.testing.assert_allclose(spec.B_alloc, WU2018_B, rtol=0, atol=2e-3)


def test_parallel_axis_theorem_wu2018():
    spec = load_spec("bluerov2_heavy_wu2018")
    m, r = spec.mass, np.array([0.0, 0.0, 0.02])
    np.testing.assert_array_equal(spec.r_g, r)
    # Huygens-Steiner written independently: I_O = I_CG + m (|r|^2 1 - r r^T)
    expected = np.diag([0.16] * 3) + m * (r @ r * np.eye(3) - np.outer(r, r))
    np.testing.assert_allclose(spec.inertia_co, expected, atol=1e-15)
    np.testing.assert_allclose(np.diag(spec.inertia_co), [0.1646, 0.1646, 0.16], atol=1e-15)
    np.testing.assert_allclose(spec.M_RB[:3, 3:], -m * skew(r), atol=1e-15)
    np.testing.assert_allclose(spec.M_RB, spec.M_RB.T, atol=0)


def test_wu2018_restoring():
    spec = load_spec("bluerov2_heavy_wu2018")
    assert round(spec.W, 1) == 112.8
    assert spec.B == pytest.approx(114.8, abs=1e-9)


def test_inertia_given_about_co_round_trips(default_data):
    wu = load_spec("bluerov2_heavy_wu2018")
    default_data["rigid_body"].update(mass=wu.mass, r_g=wu.r_g.tolist(),
                                      inertia=wu.inertia_co.tolist(), inertia_about="CO")
    spec = parse_spec(default_data)
    np.testing.assert_allclose(spec.inertia_cg, wu.inertia_cg, atol=1e-15)
    np.testing.assert_allclose(spec.inertia_co, wu.inertia_co, atol=1e-15)
    assert spec.inertia_about == "CO"


def test_bluerov2_pitch_is_not_controllable():
    spec = load_spec("bluerov2")
    assert spec.controlled_dofs == (0, 1, 2, 3, 5)
    s = np.linalg.svd(spec.B_alloc, compute_uv=False)
    assert s[-1] < 1e-12 * s[0]                            # rank 5 over all six DOFs
    data = copy.deepcopy(spec.data)
    data["allocation"]["controlled_dofs"] = list(DOF_NAMES)
    (problem,) = problems_of(data)
    assert problem.startswith("allocation.controlled_dofs:")
    assert "rank" in problem and "is 5 < 6" in problem and "pitch" in problem


def test_spec_is_immutable(default_spec):
    with pytest.raises(ValueError):
        default_spec.r_g[0] = 1.0
    with pytest.raises(AttributeError):
        default_spec.mass = 1.0


def test_spec_hash_stable_and_canonical(default_spec, default_data):
    h = default_spec.spec_hash()
    assert len(h) == 64 and int(h, 16) >= 0
    assert parse_spec(default_data).spec_hash() == h
    default_data["rigid_body"]["mass"] = 13.5000001
    assert parse_spec(default_data).spec_hash() != h
    default_data["rigid_body"]["mass"] = 14
    integer = parse_spec(default_data)
    default_data["rigid_body"]["mass"] = 14.0
    assert parse_spec(default_data).spec_hash() == integer.spec_hash()
    json.dumps(default_spec.data)                          # plain data
    # another interpreter (another hash seed) gives the same hash
    code = "from codegen.spec import load_spec; print(load_spec().spec_hash())"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == h


def test_parse_does_not_mutate_input(default_data):
    before = copy.deepcopy(default_data)
    parse_spec(default_data)
    assert default_data == before


def test_validation_writes_no_files(default_data, monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    import builtins
    import io

    def no_open(*args, **kwargs):
        raise AssertionError(f"validation opened a file: {args}")
    monkeypatch.setattr(builtins, "open", no_open)
    monkeypatch.setattr(io, "open", no_open)
    parse_spec(default_data)
    default_data["rigid_body"]["mass"] = -1
    problems_of(default_data)
    assert list(tmp_path.iterdir()) == []


def test_summary_contents(default_spec):
    text = S.summary(default_spec)
    for fragment in ("bluerov2_heavy", "von Benzon", "W = 132.57 N", "B = 131.59 N",
                     "W - B = +0.98 N", "T8", "rank 6 of 6", "condition number", "NED", "SNAME"):
        assert fragment in text, fragment


# ------------------------------------------------------------------------------------------
# Bad specs: each mutation of the default gives exactly one problem naming field and rule.


def _set(*keys_and_value):
    *keys, value = keys_and_value

    def mutate(d):
        for k in keys[:-1]:
            d = d[k]
        d[keys[-1]] = value(d[keys[-1]]) if callable(value) else value
    return mutate


def _delete(*keys):
    def mutate(d):
        for k in keys[:-1]:
            d = d[k]
        del d[keys[-1]]
    return mutate


def _rename(*keys_and_new):
    *keys, new = keys_and_new

    def mutate(d):
        for k in keys[:-1]:
            d = d[k]
        d[new] = d.pop(keys[-1])
    return mutate


def _full(diag, **entries):
    A = np.diag(np.asarray(diag, dtype=float))
    for key, v in entries.items():
        i, j = int(key[1]), int(key[2])
        A[i, j] = v
    return A.tolist()


def _quadratic_model(d):
    d["thrust_models"]["T200"] = {"kind": "quadratic", "K": -1.0}


def _t200_full_range(d):
    del d["thrust_models"]["T200"]["n_range"]


def _drop_vertical_thrusters(d):
    d["thrusters"] = d["thrusters"][:4]


def _duplicate_name(d):
    d["thrusters"][3]["name"] = "T1"


M_A = [6.36, 7.12, 18.68, 0.189, 0.135, 0.222]
D_L = [13.7, 0.0, 33.0, 0.0, 0.8, 0.0]

BAD_SPECS = [
    # (mutation, field named by the problem, fragment of the rule)
    pytest.param(_set("rigid_body", "mass", -1.0), "rigid_body.mass", "must be > 0 (got -1.0)",
                 id="mass-negative"),
    pytest.param(_set("rigid_body", "mass", 0), "rigid_body.mass", "must be > 0", id="mass-zero"),
    pytest.param(_set("rigid_body", "mass", True), "rigid_body.mass", "not a boolean",
                 id="mass-bool"),
    pytest.param(_set("rigid_body", "mass", "13.5"), "rigid_body.mass", "must be a number",
                 id="mass-string"),
    pytest.param(_set("rigid_body", "mass", float("nan")), "rigid_body.mass", "finite",
                 id="mass-nan"),
    pytest.param(_rename("rigid_body", "mass", "mas"), "rigid_body.mas",
                 "did you mean 'mass'? it is required and missing", id="mass-misspelt"),
    pytest.param(_set("rigid_body", "r_g", [0.0, 0.0]), "rigid_body.r_g", "list of 3 numbers",
                 id="r_g-two-numbers"),
    pytest.param(_set("rigid_body", "inertia", _full([0.26, 0.23, 0.37], e01=0.01)),
                 "rigid_body.inertia", "symmetric", id="inertia-not-symmetric"),
    pytest.param(_set("rigid_body", "inertia", [0.26, 0.23, -0.37]), "rigid_body.inertia",
                 "positive definite", id="inertia-not-positive-definite"),
    pytest.param(_set("rigid_body", "inertia", [0.1, 0.1, 0.37]), "rigid_body.inertia",
                 "triangle inequality", id="inertia-triangle-inequality"),
    pytest.param(_set("rigid_body", "inertia_about", "cg"), "rigid_body.inertia_about",
                 "did you mean 'CG'?", id="inertia_about-unknown"),
    pytest.param(_set("added_mass", "M_A", M_A[:5]), "added_mass.M_A",
                 "6 numbers (diagonal) or a 6x6 nested list", id="added-mass-5-numbers"),
    pytest.param(_set("added_mass", "M_A", lambda v: [r[:5] if i == 2 else r for i, r in
                                                      enumerate(_full(v))]),
                 "added_mass.M_A", "ragged 6x6 matrix: row 2 has 5", id="added-mass-ragged"),
    pytest.param(_set("added_mass", "M_A", _full(M_A, e05=0.5)), "added_mass.M_A", "symmetric",
                 id="added-mass-not-symmetric"),
    pytest.param(_set("added_mass", "M_A", [-6.36] + M_A[1:]), "added_mass.M_A",
                 "positive semi-definite", id="added-mass-not-psd"),
    pytest.param(_set("added_mass", "M_A", [1e12] + M_A[1:5] + [-200.0]), "added_mass.M_A",
                 "M = M_RB + M_A must be positive definite", id="total-mass-not-pd"),
    pytest.param(_set("damping", "linear", [-13.7] + D_L[1:]), "damping.linear",
                 "diagonal must be >= 0", id="linear-damping-negative"),
    pytest.param(_set("damping", "linear", _full(D_L, e01=50.0, e10=50.0)), "damping.linear",
                 "symmetric part", id="linear-damping-full-not-psd"),
    pytest.param(_set("damping", "quadratic", lambda v: v[:3] + [-1.0] + v[4:]),
                 "damping.quadratic", "must be >= 0 in matrix sign, d_Q = -[X_u|u| ...] (got roll -1.0)",
                 id="quadratic-damping-negative"),
    pytest.param(_set("damping", "quadratic", lambda v: v[:5]), "damping.quadratic",
                 "list of 6 numbers", id="quadratic-damping-5-numbers"),
    pytest.param(_set("restoring", "rho", 0.0), "restoring.rho", "must be > 0", id="rho-zero"),
    pytest.param(_set("restoring", "g", -9.82), "restoring.g", "must be > 0", id="g-negative"),
    pytest.param(_set("restoring", "volume", float("inf")), "restoring.volume", "finite",
                 id="volume-inf"),
    pytest.param(_delete("restoring", "volume"), "restoring.volume", "missing required key",
                 id="volume-missing"),
    pytest.param(_set("restoring", "r_b", [0, "a", 0]), "restoring.r_b[1]", "must be a number",
                 id="r_b-element-not-number"),
    pytest.param(_set("units", "length", "mm"), "units.length", 'must be "m"',
                 id="units-millimetres"),
    pytest.param(_rename("units", "force", "forces"), "units.forces", "did you mean 'force'?",
                 id="units-key-misspelt"),
    pytest.param(_set("vehicle", "name", "BlueROV2"), "vehicle.name",
                 "lower-case C identifier", id="name-upper-case"),
    pytest.param(_set("vehicle", "name", "2rov"), "vehicle.name", "C identifier",
                 id="name-starts-with-digit"),
    pytest.param(_set("vehicle", "sources", []), "vehicle.sources", "at least one",
                 id="sources-empty"),
    pytest.param(_rename("allocation", "alocation"), "alocation",
                 "unknown table (did you mean 'allocation'?)", id="table-misspelt"),
    pytest.param(_set("controll", {"q1": 1.0}), "controll",
                 "unknown table (did you mean 'control'?)", id="table-misspelt-control"),
    # controller weights and gains (the paper's (9), (13), (26)-(27))
    pytest.param(_set("control", "R", [0.1, 0.2, 0.1, 0.1, 0.1, 0.1]), "control.R",
                 "solution only for R = r1*I", id="control-R-not-scalar"),
    pytest.param(_set("control", "R", -0.1), "control.R", "must be > 0", id="control-R-negative"),
    pytest.param(_set("control", "q1", 0.0), "control.q1", "must be > 0", id="control-q1-zero"),
    pytest.param(_set("control", "q2", [1.0, 1.0, -1.0, 4.0, 4.0, 1.0]), "control.q2",
                 "K is positive definite", id="control-q2-negative"),
    pytest.param(_set("control", "q2", [1.0, 1.0]), "control.q2", "list of 6 numbers",
                 id="control-q2-shape"),
    pytest.param(_set("control", "zeta", [1.0, 1.0, 0.0, 1.0, 1.0, 1.0]), "control.zeta",
                 "must be > 0", id="control-zeta-zero"),
    pytest.param(_set("control", "period", float("nan")), "control.period", "must be finite",
                 id="control-period-nan"),
    pytest.param(_set("control", "adapt", ["mass", "inertia"]), "control.adapt",
                 "distinct groups", id="control-adapt-unknown-group"),
    pytest.param(_set("control", "K_theta", {"mass": 1.0, "dampng": 1.0}),
                 "control.K_theta.dampng", "did you mean 'damping'", id="control-gain-misspelt"),
    pytest.param(_set("control", "K_theta", {"mass": 0.0}), "control.K_theta.mass",
                 "must be > 0", id="control-gain-zero"),
    pytest.param(_set("control", "projection", "yes"), "control.projection", "true or false",
                 id="control-projection-not-bool"),
    pytest.param(_delete("control", "omega"), "control.omega", "missing required key",
                 id="control-omega-missing"),
    pytest.param(_set("control", "bounds", {"M_71": [1.0, 2.0]}), "control.bounds.M_71",
                 "unknown base parameter", id="control-bounds-unknown-name"),
    pytest.param(_set("control", "bounds", {"M_11": [30.0, 10.0]}), "control.bounds.M_11",
                 "min must be < max", id="control-bounds-reversed"),
    pytest.param(_set("control", "bounds", {"DQ_1": [1.0]}), "control.bounds.DQ_1",
                 "list of 2 numbers", id="control-bounds-shape"),
    pytest.param(_set("rigid_body", "r_g", [1e308, 0.0, 0.0]), "rigid_body.r_g[0]",
                 "must be within", id="magnitude-overflows"),
    pytest.param(_delete("restoring"), "restoring", "missing required table",
                 id="table-missing"),
    pytest.param(_set("rigid_body", 5), "rigid_body", "must be a table", id="table-is-number"),
    pytest.param(_set("thrusters", 0, "direction", [1.0, 1.0, 0.0]), "thrusters[0].direction",
                 "|d| = 1.41421356", id="direction-not-unit"),
    pytest.param(_set("thrusters", 0, "direction", [0.0, 0.0, 0.0]), "thrusters[0].direction",
                 "|d| = 0", id="direction-zero"),
    pytest.param(_set("thrusters", 2, "position", [0.1, 0.2]), "thrusters[2].position",
                 "list of 3 numbers", id="position-two-numbers"),
    pytest.param(_duplicate_name, "thrusters[3].name", "duplicate thruster name 'T1'",
                 id="thruster-name-duplicate"),
    pytest.param(_set("thrusters", 1, "model", "T300"), "thrusters[1].model",
                 "unknown thrust model \"T300\" (did you mean 'T200'?)", id="thrust-model-unknown"),
    pytest.param(_set("thrusters", 1, "thrust_min", 30.4), "thrusters[1].thrust_min",
                 "must be < thrust_max", id="thrust-min-not-below-max"),
    pytest.param(_set("thrusters", 1, "thrust_max", 50.0), "thrusters[1].thrust_max",
                 "within the range", id="thrust-max-outside-model-range"),
    pytest.param(_rename("thrusters", 1, "thrust_max", "thrust_maximum"),
                 "thrusters[1].thrust_maximum", "did you mean 'thrust_max'?",
                 id="thruster-key-misspelt"),
    pytest.param(_set("thrusters", []), "thrusters", "at least one", id="no-thrusters"),
    pytest.param(_t200_full_range, "thrust_models.T200",
                 "strictly increasing on n_range [-1.0, 1.0]", id="polynomial-not-increasing"),
    pytest.param(_set("thrust_models", "T200", "powers", [9, 7, 5, 3, 1, 0]),
                 "thrust_models.T200.coefficients", "list of 6 numbers",
                 id="polynomial-length-mismatch"),
    pytest.param(lambda d: d["thrust_models"]["T200"].update(
        powers=[9, 7, 5, 3, 1, 0], coefficients=[-140.3, 389.9, -404.1, 176.0, 8.9, 0.5]),
        "thrust_models.T200.coefficients", "F(0) must be 0", id="polynomial-f0-nonzero"),
    pytest.param(_quadratic_model, "thrust_models.T200.K", "must be > 0", id="quadratic-K-negative"),
    pytest.param(_set("thrust_models", "T200", "K", 40.0), "thrust_models.T200.K",
                 'only used by kind = "quadratic"', id="polynomial-with-K"),
    pytest.param(_set("thrust_models", "T200", "kind", "polynomal"), "thrust_models.T200.kind",
                 "did you mean 'polynomial'?", id="thrust-kind-misspelt"),
    pytest.param(_set("thrust_models", "T200", "n_range", [0.0, 1.0]),
                 "thrust_models.T200.n_range", "n_min < 0 < n_max", id="n_range-invalid"),
    pytest.param(_set("allocation", "controlled_dofs", ["surge", "swey"]),
                 "allocation.controlled_dofs", "did you mean 'sway'?", id="dof-misspelt"),
    pytest.param(_set("allocation", "controlled_dofs", ["surge", "surge"]),
                 "allocation.controlled_dofs", "duplicate DOF 'surge'", id="dof-duplicate"),
    pytest.param(_set("allocation", "controlled_dofs", []), "allocation.controlled_dofs",
                 "non-empty", id="dofs-empty"),
    pytest.param(_set("allocation", "weights", [1.0] * 7), "allocation.weights",
                 "one weight per thruster, 8 numbers (got 7 values)", id="weights-wrong-count"),
    pytest.param(_set("allocation", "weights", [1.0] * 7 + [0.0]), "allocation.weights[7]",
                 "must be > 0", id="weight-zero"),
    pytest.param(_set("allocation", "method", "constrianed"), "allocation.method",
                 "did you mean 'constrained'?", id="allocation-method-misspelt"),
    pytest.param(_set("allocation", "priority", {"heave": 0.0}), "allocation.priority.heave",
                 "must be > 0", id="priority-zero"),
    pytest.param(_set("allocation", "priority", {"heaev": 10.0}), "allocation.priority.heaev",
                 "unknown DOF (did you mean 'heave'?)", id="priority-dof-misspelt"),
    pytest.param(_set("allocation", "priority", [100.0]), "allocation.priority",
                 "must be a table of DOF names", id="priority-not-a-table"),
    pytest.param(_set("allocation", "epsilon", 0.0), "allocation.epsilon", "must be > 0",
                 id="epsilon-zero"),
    pytest.param(_set("allocation", "epsilon", 2.0), "allocation.epsilon", "must be in (0, 1]",
                 id="epsilon-above-one"),
    pytest.param(_drop_vertical_thrusters, "allocation.controlled_dofs",
                 "is 3 < 6; not independently reachable: heave, roll, pitch",
                 id="allocation-rank-deficient"),
]


@pytest.mark.parametrize("mutate, field, fragment", BAD_SPECS)
def test_bad_spec_reports_one_problem(default_data, mutate, field, fragment):
    mutate(default_data)
    problems = problems_of(default_data)
    assert len(problems) == 1, problems
    assert problems[0].startswith(field + ": "), problems[0]
    assert fragment in problems[0], problems[0]


def test_bad_spec_table_is_large_enough():
    assert len(BAD_SPECS) >= 18
    assert len({p.id for p in BAD_SPECS}) == len(BAD_SPECS)


def test_several_errors_one_problem_each(default_data):
    default_data["rigid_body"]["mass"] = -13.5
    default_data["units"]["angle"] = "deg"
    default_data["thrusters"][4]["direction"] = [0.0, 0.0, -2.0]
    default_data["damping"]["quadratic"][0] = -141.0
    default_data["vehicle"]["colour"] = "blue"
    problems = problems_of(default_data)
    fields = sorted(p.split(": ")[0] for p in problems)
    assert fields == sorted(["rigid_body.mass", "units.angle", "thrusters[4].direction",
                             "damping.quadratic", "vehicle.colour"]), problems
    with pytest.raises(SpecError) as info:
        parse_spec(default_data)
    assert str(info.value) == "\n".join(problems)
    assert isinstance(info.value, ValueError)


def test_direction_message_suggests_normalised_vector(default_data):
    default_data["thrusters"][0]["direction"] = [0.0, 3.0, 4.0]
    (problem,) = problems_of(default_data)
    assert "|d| = 5" in problem and "normalise it: [0.0, 0.6, 0.8]" in problem


def test_non_monotone_curve_suggests_n_range(default_data):
    del default_data["thrust_models"]["T200"]["n_range"]
    (problem,) = problems_of(default_data)
    assert "n_range = [-0.971, 0.971]" in problem


def test_not_a_table_document():
    with pytest.raises(SpecError, match="must be a TOML document"):
        parse_spec([1, 2, 3])


def test_full_matrices_accepted(default_data):
    default_data["added_mass"]["M_A"] = _full(M_A, e04=0.01, e40=0.01)
    default_data["damping"]["linear"] = _full(D_L, e02=1.0)
    spec = parse_spec(default_data)
    assert not spec.M_A_diagonal and not spec.D_L_diagonal
    assert spec.M_A[0, 4] == spec.M_A[4, 0] == 0.01 and spec.D_L[0, 2] == 1.0


def test_allocation_table_optional(default_data):
    del default_data["allocation"]
    spec = parse_spec(default_data)
    assert spec.controlled_dofs == tuple(range(6))
    default_data["allocation"] = {"controlled_dofs": ["yaw", "surge"], "weights": [2.0] * 8}
    spec = parse_spec(default_data)
    assert spec.controlled_dofs == (0, 5)
    np.testing.assert_array_equal(spec.allocation_weights, [2.0] * 8)


def test_allocation_method_and_priorities(default_data):
    spec = parse_spec(default_data)
    assert spec.allocation_method == "scale" and spec.allocation_epsilon == 1e-3
    np.testing.assert_array_equal(spec.allocation_priority, np.ones(6))
    default_data["allocation"].update(method="constrained", epsilon=0.01,
                                      priority={"heave": 100.0, "pitch": 50})
    spec = parse_spec(default_data)
    assert spec.allocation_method == "constrained" and spec.allocation_epsilon == 0.01
    np.testing.assert_array_equal(spec.allocation_priority, [1, 1, 100, 1, 50, 1])
    default_data["allocation"]["controlled_dofs"] = ["surge", "sway", "heave", "roll", "yaw"]
    with pytest.raises(SpecError, match=r"allocation.priority.pitch: must name a controlled DOF"):
        parse_spec(default_data)


def test_constrained_allows_at_most_twelve_thrusters(default_data):
    default_data["allocation"]["method"] = "constrained"
    extra = [dict(t, name=f"{t['name']}_b") for t in default_data["thrusters"][:5]]
    default_data["thrusters"] += extra
    with pytest.raises(SpecError, match=r'allocation.method: "constrained" solves a box QP of at '
                                        r"most 12 thrusters \(got 13\)"):
        parse_spec(default_data)


def test_thrust_limits_default_to_model_range(default_data):
    for t in default_data["thrusters"]:
        del t["thrust_min"], t["thrust_max"]
    spec = parse_spec(default_data)
    lo, hi = spec.thrusters[0].model.thrust_range
    assert (spec.thrusters[0].thrust_min, spec.thrusters[0].thrust_max) == (lo, hi)
    assert hi == pytest.approx(30.621, abs=1e-3)


# ------------------------------------------------------------------------------------------
# Errors from files


def test_toml_syntax_error_names_line(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text('[vehicle]\nname = "x"\nsources = = ["a"]\n')
    with pytest.raises(SpecError) as info:
        load_spec(str(path))
    (problem,) = info.value.problems
    assert str(path) in problem and "TOML syntax error" in problem and "line 3" in problem


def test_missing_file(tmp_path):
    path = tmp_path / "nope.toml"
    with pytest.raises(SpecError, match="no such file"):
        load_spec(str(path))


def test_unknown_vehicle_name_suggests_shipped():
    with pytest.raises(SpecError) as info:
        S.resolve("bluerov3")
    (problem,) = info.value.problems
    assert "not a shipped vehicle (did you mean 'bluerov2'?)" in problem
    assert "bluerov2_heavy_wu2018" in problem


def test_load_from_path_round_trips(tmp_path, default_spec):
    path = tmp_path / "copy.toml"
    path.write_bytes(default_spec.path.read_bytes())
    spec = load_spec(path)
    assert spec.path == path and spec.spec_hash() == default_spec.spec_hash()


def test_invalid_file_reports_all_problems(tmp_path):
    text = load_spec().path.read_text().replace("mass = 13.5", "mass = -13.5")
    text = text.replace('length = "m"', 'length = "ft"')
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(SpecError) as info:
        load_spec(path)
    assert [p.split(":")[0] for p in info.value.problems] == ["units.length", "rigid_body.mass"]
    assert info.value.path == path


@pytest.mark.parametrize("name", S.shipped_vehicles())
def test_dump_toml_round_trips(name):
    """A spec built in memory is written to generated/<vehicle>/spec.toml as TOML that reads
    back to the same data (the oracle reads that file)."""
    import tomllib

    data = tomllib.loads(S.resolve(name).read_text())
    data["control"]["bounds"] = {"M_11": [1.0, 30.0]}
    text = S.dump_toml(data)
    assert tomllib.loads(text) == data
    assert S.parse_spec(data).source == text
    assert S.load_spec(name).source == S.resolve(name).read_text()
