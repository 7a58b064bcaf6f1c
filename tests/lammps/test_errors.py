"""Bad inputs give one clear ERROR naming the problem (and warnings outside the model's range of validity)."""

import pytest

from helpers import DENSITY, new_lammps, run_lmp, two_grains

GOOD = "young 1e4 poisson 0.3 friction 0.3"


def _box(lmp, style="sphere", vel=True):
    for c in ["units lj", f"atom_style {style}", "boundary f f f",
              *(["comm_modify vel yes"] if vel else []),
              "region box block -5 5 -5 5 -5 5", "create_box 1 box",
              "create_atoms 1 single 0 0 0", "create_atoms 1 single 1.05 0 0"]:
        lmp.command(c)
    if style == "sphere":
        lmp.command(f"set atom * diameter 1.0 density {DENSITY!r}")


def _two_types(lmp, *pair_lines):
    """Two grains of types 1 and 2, then the given pair_style/pair_coeff lines."""
    for c in ["units lj", "atom_style sphere", "comm_modify vel yes",
              "region box block -5 5 -5 5 -5 5", "create_box 2 box",
              "create_atoms 1 single 0 0 0", "create_atoms 2 single 2 0 0",
              f"set atom * diameter 1.0 density {DENSITY!r}", *pair_lines]:
        lmp.command(c)


# a touching wet pair that runs a few steps and writes ${out} (restart tests)
TOUCHING_PAIR_DECK = f"""
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
boundary f f f
region box block -5 5 -5 5 -5 5
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single 0.999 0 0
set atom * diameter 1.0 density {DENSITY!r}
pair_style granular/wet
pair_coeff * * {GOOD} capillary 0.1 1e-3
velocity all set 0 0 0
set atom 1 vy 0.01
fix 1 all nve/sphere
run 10
write_restart ${{out}}
"""


@pytest.mark.parametrize(
    "coeff,message",
    [
        ("young 1e4 poisson 0.3 friction 0.3 stiffness 2", "unknown keyword 'stiffness'"),
        ("young 1e4 poisson 0.3 frction 0.3", "unknown keyword 'frction'"),
        ("poisson 0.3 friction 0.3", "missing required keyword 'young'"),
        ("young 1e4 friction 0.3", "missing required keyword 'poisson'"),
        ("young 1e4 poisson 0.3", "missing required keyword 'friction'"),
        ("young 0 poisson 0.3 friction 0.3", "young must be finite and > 0"),
        ("young -5 poisson 0.3 friction 0.3", "young must be finite and > 0"),
        ("young inf poisson 0.3 friction 0.3", "Expected floating point parameter instead of 'inf'"),
        ("young nan poisson 0.3 friction 0.3", "Expected floating point parameter instead of 'nan'"),
        ("young 1e400 poisson 0.3 friction 0.3", "Floating point number 1e400 in input script or data file is out of range"),
        ("young 1e4 poisson 0.5 friction 0.3", "poisson must be in (-1, 0.5)"),
        ("young 1e4 poisson -1 friction 0.3", "poisson must be in (-1, 0.5)"),
        ("young 1e4 poisson 0.3 friction -0.1", "friction must be finite and >= 0"),
        ("young 1e4 poisson 0.3 friction 0.3 damping -1", "damping must be finite and >= 0"),
        ("young 1e4 poisson 0.3 friction 0.3 capillary -0.1 1e-3", "surface tension must be finite and >= 0"),
        ("young 1e4 poisson 0.3 friction 0.3 capillary 0.1 -1e-3", "capillary volume must be finite and > 0"),
        ("young 1e4 poisson 0.3 friction 0.3 capillary 0.1", "missing value after keyword 'capillary'"),
        ("young 1e4 poisson 0.3 friction", "missing value after keyword 'friction'"),
        ("young abc poisson 0.3 friction 0.3", "Expected floating point parameter instead of 'abc'"),
        ("young 1e4 poisson 0.3 friction 0.3 capillary 0.1 1e-3 law willett",
         "'law' is a pair_style keyword (one capillary law for the whole scene): pair_style granular/wet law willett"),
        ("young 1e4 poisson 0.3 friction 0.3 capillary 0.1 1e-3 hysteresis maybe", "maybe"),
        ("young 1e4 poisson 0.3 friction 0.3 viscosity 1e-3 1e-4", "keyword 'viscosity' needs 'capillary GAMMA VOLUME'"),
        ("young 1e4 poisson 0.3 friction 0.3 tangential_damping -0.5", "tangential_damping must be finite and >= 0, got -0.5"),
        ("young 1e4 poisson 0.3 friction 0 tangential_damping 0.5", "keyword 'tangential_damping' needs friction > 0"),
        ("young 1e4 poisson 0.3 friction 0.3 tangential_damping", "missing value after keyword 'tangential_damping'"),
        ("young 1e4 poisson 0.3 friction 0.3 capillary 0.1 1e-3 viscosity -1 1e-4", "viscosity must be finite and >= 0, got -1"),
        ("young 1e4 poisson 0.3 friction 0.3 capillary 0.1 1e-3 viscosity 1e-3 0", "the smallest gap h_min must be finite and > 0, got 0"),
        ("young 1e4 poisson 0.3 friction 0.3 capillary 0.1 1e-3 viscosity 0 -1", "the smallest gap h_min must be finite and > 0, got -1"),
        ("young 1e4 poisson 0.3 friction 0.3 capillary 0.1 1e-3 viscosity 1e-3", "missing value after keyword 'viscosity'"),
        ("young 1e4 poisson 0.3 friction 0.3 angle 20", "'angle' needs 'capillary"),
        ("young 1e4 poisson 0.3 friction 0.3 capillary 0.1 1e-3 angle 95", "angle must be in [0, 90)"),
        ("young 1e4 poisson 0.3 friction 0.3 rolling -0.1 0", "the rolling friction MU_R must be finite and >= 0, got -0.1"),
        ("young 1e4 poisson 0.3 friction 0.3 rolling 0.1 -1", "the damping ZETA_R must be finite and >= 0, got -1"),
        ("young 1e4 poisson 0.3 friction 0.3 rolling 0 0.3", "damping ZETA_R 0.3 with rolling friction 0"),
        ("young 1e4 poisson 0.3 friction 0 rolling 0.1 0.3", "keywords 'rolling' and 'twisting' need friction > 0"),
        ("young 1e4 poisson 0.3 friction 0 twisting marshall", "keywords 'rolling' and 'twisting' need friction > 0"),
        ("young 1e4 poisson 0.3 friction 0.3 twisting yes", "twisting must be 'marshall' or 'none', got 'yes'"),
        ("young 1e4 poisson 0.3 friction 0.3 rolling 0.1", "missing value after keyword 'rolling'"),
    ],
)
def test_pair_coeff_errors_name_the_problem(coeff, message):
    lmp = new_lammps()
    _box(lmp)
    lmp.command("pair_style granular/wet")
    with pytest.raises(Exception) as e:
        lmp.command(f"pair_coeff * * {coeff}")
    assert message in str(e.value)
    lmp.close()


def test_pair_style_unknown_keyword():
    lmp = new_lammps()
    _box(lmp)
    with pytest.raises(Exception, match="unknown keyword 'partners'"):
        lmp.command("pair_style granular/wet partners 10")
    with pytest.raises(Exception, match="max_partners must be >= 1"):
        lmp.command("pair_style granular/wet max_partners 0")
    lmp.close()


def test_atom_style_without_radius():
    lmp = new_lammps()
    _box(lmp, style="atomic")
    lmp.command("mass 1 1.0")
    lmp.command("pair_style granular/wet")
    lmp.command(f"pair_coeff * * {GOOD}")
    with pytest.raises(Exception, match="requires atom_style sphere"):
        lmp.command("run 0")
    lmp.close()


def test_missing_ghost_velocities():
    lmp = new_lammps()
    _box(lmp, vel=False)
    lmp.command("pair_style granular/wet")
    lmp.command(f"pair_coeff * * {GOOD}")
    with pytest.raises(Exception, match="comm_modify vel yes"):
        lmp.command("run 0")
    lmp.close()


@pytest.mark.parametrize("nprocs", [1, 2])
def test_too_many_partners_is_an_error(tmp_path, nprocs):
    """On 2 ranks (newton off) all grains sit in the upper half of x, on rank 1 alone: an error
    found there must still print its ERROR line (error->one writes only where a rank has a
    screen)."""
    deck = tmp_path / "crowd.in"
    deck.write_text(f"""
units lj
atom_style sphere
comm_modify vel yes
boundary p p p
processors 2 1 1
lattice fcc 1.5
region box block 0 8 0 4 0 4
region crowd block 4.5 7.5 0 4 0 4
create_box 1 box
create_atoms 1 region crowd
set atom * diameter 1.0 density {DENSITY!r}
pair_style granular/wet max_partners 4
pair_coeff * * {GOOD} capillary 0.1 1e-3
fix 1 all nve/sphere
run 10
""".replace("processors 2 1 1", "processors 2 1 1\nnewton off" if nprocs == 2 else ""))
    r = run_lmp(deck, cwd=tmp_path, nprocs=nprocs)
    assert r.returncode != 0
    assert "bridged or touching partners, more than max_partners 4" in r.stdout + r.stderr


@pytest.mark.parametrize("eta,warned", [(0.001, False), (5.0, True)])
def test_a_stiff_viscous_bridge_is_warned(tmp_path, eta, warned):
    """The viscous force is explicit: a rate 6 pi eta R*^2 / (h_min m*) near 2 / dt is warned at
    init, with the type, and a moderate one is not."""
    deck = tmp_path / "visc.in"
    deck.write_text(_two_grain_deck(f"* * {GOOD} capillary 0.1 1e-3 hysteresis no viscosity {eta} 1e-4",
                                    x2=1.05, ntypes=2, run="timestep 1e-4\nrun 0"))
    r = run_lmp(deck, cwd=tmp_path)
    assert r.returncode == 0, r.stdout[-2000:]
    assert ("viscous bridges of type 2 damp at" in r.stdout) == warned, r.stdout[-2000:]


@pytest.mark.parametrize("zeta_t,warned", [(1.0, False), (10.0, True)])
def test_an_unstable_tangential_dashpot_is_warned(tmp_path, zeta_t, warned):
    """The tangential dashpot is explicit: a contact whose points it damps at
    7 zeta_t sqrt(K_T/m*) near 1 / dt (overlap 2e-3, dt 2e-3: 2.8 at zeta_t 10, 0.28 at 1) is
    warned at a neighbour build, naming an atom, once."""
    deck = tmp_path / "td.in"
    deck.write_text(_two_grain_deck(f"* * {GOOD} tangential_damping {zeta_t}", x2=0.998,
                                    run="timestep 2e-3\nneigh_modify every 1 delay 0 check no\nrun 5"))
    r = run_lmp(deck, cwd=tmp_path)
    assert r.returncode == 0, r.stdout[-2000:]
    assert r.stdout.count("the tangential dashpot of a contact of atom") == (1 if warned else 0), r.stdout[-2000:]


def test_box_smaller_than_twice_the_cutoff(tmp_path):
    lmp = new_lammps()
    for c in ["units lj", "atom_style sphere", "comm_modify vel yes", "boundary p p p",
              "region box block 0 2.2 0 10 0 10", "create_box 1 box",
              "create_atoms 1 single 0.5 5 5", f"set atom * diameter 1.0 density {DENSITY!r}",
              "pair_style granular/wet", f"pair_coeff * * {GOOD}"]:
        lmp.command(c)
    with pytest.raises(Exception, match="not larger than twice"):
        lmp.command("run 0")
    lmp.close()


@pytest.mark.parametrize("volume,warn", [(1e-3, False), (5e-5, True), (1e-2, True)])
def test_pendular_range_warning(tmp_path, volume, warn):
    deck = tmp_path / "w.in"
    deck.write_text(f"""
units lj
atom_style sphere
comm_modify vel yes
region box block -5 5 -5 5 -5 5
create_box 1 box
create_atoms 1 single 0 0 0
set atom * diameter 1.0 density {DENSITY!r}
pair_style granular/wet
pair_coeff * * {GOOD} capillary 0.1 {volume}
run 0
""")
    r = run_lmp(deck, cwd=tmp_path)
    assert r.returncode == 0, r.stdout
    assert ("outside the pendular range" in r.stdout) == warn


def test_restart_of_another_state_format_is_refused(tmp_path):
    """Pair states of another format version (e.g. F_N^e instead of K_N) must not be misread."""
    import struct

    deck = tmp_path / "w.in"
    deck.write_text(TOUCHING_PAIR_DECK)
    read = tmp_path / "r.in"
    read.write_text("read_restart ${in}\nfix 1 all nve/sphere\nrun 1\n")
    assert run_lmp(deck, {"out": "good.restart"}, cwd=tmp_path).returncode == 0
    assert run_lmp(read, {"in": "good.restart"}, cwd=tmp_path).returncode == 0
    # each grain carries [size 14, format 6, record size 8, 1 partner, tag, 8 state values, no
    # force record (written between runs): 0]: set format to 1
    raw = (tmp_path / "good.restart").read_bytes()
    mark = struct.pack("<dddd", 14.0, 6.0, 8.0, 1.0)
    assert raw.count(mark) == 2
    (tmp_path / "old.restart").write_bytes(raw.replace(mark, struct.pack("<dddd", 14.0, 1.0, 8.0, 1.0)))
    r = run_lmp(read, {"in": "old.restart"}, cwd=tmp_path)
    assert r.returncode != 0
    assert "another format than version 6" in r.stdout + r.stderr
    # a record size this build does not know is refused by name
    (tmp_path / "odd.restart").write_bytes(raw.replace(mark, struct.pack("<dddd", 14.0, 6.0, 9.0, 1.0)))
    r = run_lmp(read, {"in": "odd.restart"}, cwd=tmp_path)
    assert r.returncode != 0 and "pair records of 9 values" in r.stdout + r.stderr
    # formats 3 (before the damping's half-kick), 4 (before the spins' half-kick) and 5 (before
    # the record size: PairState records) are still read: the same grain record without the
    # size, [13, format, 1 partner, tag, 8 values, 0], in the same room (the last value unused)

    def as_format(fmt):
        out, at = bytearray(raw), raw.find(mark)
        while at >= 0:
            body = raw[at + 32:at + 32 + 9 * 8]    # tag and the 8 state values
            out[at:at + 14 * 8] = struct.pack("<ddd", 13.0, fmt, 1.0) + body + struct.pack("<dd", 0.0, 0.0)
            at = raw.find(mark, at + 1)
        return bytes(out)

    for fmt in (3.0, 4.0, 5.0):
        (tmp_path / "fold.restart").write_bytes(as_format(fmt))
        assert run_lmp(read, {"in": "fold.restart"}, cwd=tmp_path).returncode == 0, fmt
    # the pair style's settings lead with a magic number and a version: a file without them
    # (written before format 2) is refused before anything is misread
    head = struct.pack("<iii", 0x67775754, 7, 0)    # max_partners none
    assert raw.count(head) == 1
    (tmp_path / "older.restart").write_bytes(raw.replace(head, struct.pack("<iii", 32, 7, 32)))
    r = run_lmp(read, {"in": "older.restart"}, cwd=tmp_path)
    assert r.returncode != 0
    assert "written by a version older than restart format 2" in r.stdout + r.stderr
    # versions 6 (10 reals per type pair: no rolling resistance), 5 (9 reals: no tangential
    # damping), 4 (7 reals: no viscosity), 3 (the law in each type pair's record) and 2 (no
    # time_order either) are read; the law of the wet pairs of 2 and 3 becomes the scene's:
    # written again, the file says willett (2)
    layout = "<iiidii i 13d 2i"    # version 7: ..., max_overlap, time_order, law; pair 1 1
    at = raw.index(head)
    v = list(struct.unpack_from(layout, raw, at))
    assert v[3:6] == [0.1, 2, 1] and v[6] == 1    # max_overlap, time_order, law radius; setflag
    assert v[14:20] == [0.0] * 6    # no viscosity, tangential damping, rolling, twisting
    rest = raw[at + struct.calcsize(layout):]
    record = struct.pack("<i7d", *v[6:14])
    hysteresis, explicit = v[20:22]
    old = {6: struct.pack("<iiidii", 0x67775754, 6, 32, 0.1, 2, 2) + struct.pack("<i10d", *v[6:17])
              + struct.pack("<2i", hysteresis, explicit),
           5: struct.pack("<iiidii", 0x67775754, 5, 32, 0.1, 2, 2) + struct.pack("<i9d", *v[6:16])
              + struct.pack("<2i", hysteresis, explicit),
           4: struct.pack("<iiidii", 0x67775754, 4, 32, 0.1, 2, 2) + record + struct.pack("<2i", hysteresis, explicit),
           3: struct.pack("<iiidi", 0x67775754, 3, 32, 0.1, 2) + record + struct.pack("<3i", hysteresis, 2, explicit),
           2: struct.pack("<iiid", 0x67775754, 2, 32, 0.1) + record + struct.pack("<3i", hysteresis, 2, explicit)}
    rewrite = tmp_path / "rewrite.in"
    rewrite.write_text("read_restart ${in}\nwrite_restart again.restart\n")
    for version, settings in old.items():
        f = tmp_path / f"v{version}.restart"
        f.write_bytes(raw[:at] + settings + rest)
        r = run_lmp(read, {"in": f.name}, cwd=tmp_path)
        assert r.returncode == 0, r.stdout[-2000:]
        assert run_lmp(rewrite, {"in": f.name}, cwd=tmp_path).returncode == 0
        again = (tmp_path / "again.restart").read_bytes()
        w = struct.unpack_from(layout, again, again.index(struct.pack("<ii", 0x67775754, 7)))
        assert w[4:6] == (2, 2), (version, w[4:6])    # time_order 2 (v2: the default), willett
        assert w[2] == 32    # the old files' capacity is kept as a limit: they run as before


@pytest.mark.parametrize("args,message", [
    ("max_overlap 0", "max_overlap must be in (0, 1]"),
    ("max_overlap 1.5", "max_overlap must be in (0, 1]"),
    ("max_overlap -0.1", "max_overlap must be in (0, 1]"),
    ("max_overlap abc", "Expected floating point parameter instead of 'abc'"),
    ("max_overlap", "missing value after keyword max_overlap"),
    ("max_partners 8 max_overlap", "missing value after keyword max_overlap"),
    ("max_partners 2.5", "Expected integer parameter instead of '2.5'"),
    ("time_order", "missing value after keyword time_order"),
    ("time_order 3", "time_order must be 1 or 2, got '3'"),
    ("time_order two", "time_order must be 1 or 2, got 'two'"),
    ("order 2", "unknown keyword 'order' (known: law, max_partners, max_overlap, time_order, kernel)"),
    ("law maugis", "unknown law 'maugis' (paper, radius or willett)"),
    ("law", "missing value after keyword law"),
    ("kernel vector", "kernel must be block or pair, got 'vector'"),
])
def test_pair_style_values_are_checked(args, message):
    lmp = new_lammps()
    _box(lmp)
    with pytest.raises(Exception) as e:
        lmp.command(f"pair_style granular/wet {args}")
    assert message in str(e.value)
    lmp.close()


@pytest.mark.parametrize("limit,fails", [(None, True), (0.3, False)])
def test_overlap_beyond_the_limit_stops_the_run(limit, fails):
    """Grains 20 % of a diameter into each other: default limit 10 % -> a clear ERROR."""
    lmp = two_grains(GOOD, 0.8)
    if limit is not None:
        lmp.command(f"pair_style granular/wet max_overlap {limit}")
        lmp.command(f"pair_coeff * * {GOOD}")
    lmp.command("fix 1 all nve/sphere")
    if fails:
        with pytest.raises(Exception) as e:
            lmp.command("run 0")
        msg = str(e.value)
        assert "grains 1 and 2 overlap by 0.2 = 0.2 of the smaller diameter" in msg
        assert "time step is too large" in msg and "max_overlap 0.1" in msg
    else:
        lmp.command("run 0")
    lmp.close()


def test_non_finite_force_is_stopped_and_named():
    """A NaN in the input (here a velocity) must not spread silently through the run."""
    lmp = two_grains(GOOD, 0.999)
    lmp.command("fix 1 all nve/sphere")
    lmp.command("run 0")
    v = lmp.extract_atom("v")
    v[0][0] = float("nan")      # grain 1 (atoms are in id order: no sorting has happened)
    with pytest.raises(Exception) as e:
        lmp.command("run 1")
    assert "non-finite force on grain" in str(e.value)
    lmp.close()


def test_pair_hybrid_sub_style_is_refused():
    lmp = new_lammps()
    _two_types(lmp, "pair_style hybrid granular/wet lj/cut 1.0", f"pair_coeff 1 1 granular/wet {GOOD}",
               "pair_coeff 1 2 lj/cut 0.0 1.0", "pair_coeff 2 2 lj/cut 0.0 1.0")
    with pytest.raises(Exception, match="cannot be a sub-style of pair_style hybrid"):
        lmp.command("run 0")
    lmp.close()


def test_truncated_restart_file_is_an_error_not_a_crash(tmp_path):
    deck = tmp_path / "w.in"
    deck.write_text(TOUCHING_PAIR_DECK)
    assert run_lmp(deck, {"out": "good.restart"}, cwd=tmp_path).returncode == 0
    raw = (tmp_path / "good.restart").read_bytes()
    read = tmp_path / "r.in"
    read.write_text("read_restart ${in}\nfix 1 all nve/sphere\nrun 1\n")
    for k, cut in enumerate((len(raw) // 3, len(raw) - 40)):
        (tmp_path / f"cut{k}.restart").write_bytes(raw[:cut])
        r = run_lmp(read, {"in": f"cut{k}.restart"}, cwd=tmp_path, timeout=60)
        assert r.returncode > 0, "must exit with an error, not a signal"
        assert "ERROR" in r.stdout + r.stderr


def _two_grain_deck(coeff, x2=0.999, ntypes=1, run="run 2"):
    """A deck of two grains of the last type on the x axis (grain 2 at x2) with 'pair_coeff COEFF'."""
    return f"""
units lj
atom_style sphere
comm_modify vel yes
region box block -5 5 -5 5 -5 5
create_box {ntypes} box
create_atoms {ntypes} single 0 0 0
create_atoms {ntypes} single {x2!r} 0 0
set atom * diameter 1.0 density {DENSITY!r}
pair_style granular/wet
pair_coeff {coeff}
fix 1 all nve/sphere
{run}
"""


def _coeff_mutations(n, seed=2024):
    """Random token mutations of valid pair_coeff lines: drops, swaps, duplicates, garbage."""
    import random

    rng = random.Random(seed)
    base = "* * young 1e4 poisson 0.3 friction 0.3 damping 0.5 capillary 0.1 1e-3 angle 10 hysteresis no".split()
    junk = ["", "-1", "0", "1e400", "nan", "inf", "abc", "young", "capillary", "law", "1e-300", "2.5.3", "#", "&"]
    out = []
    for _ in range(n):
        t = list(base)
        for _ in range(rng.randint(1, 3)):
            op, i = rng.randrange(4), rng.randrange(2, len(t)) if len(t) > 2 else 2
            if op == 0 and len(t) > 2:
                del t[i]
            elif op == 1 and len(t) > 3:
                j = rng.randrange(2, len(t))
                t[i], t[j] = t[j], t[i]
            elif op == 2:
                t.insert(i, rng.choice(t[2:]))
            else:
                t.insert(i, rng.choice(junk))
        out.append(" ".join(x for x in t if x))
    return out


def test_pair_coeff_fuzz_never_crashes(tmp_path):
    """60 mutated pair_coeff lines: each is accepted or rejected with one ERROR line, never a
    crash or a hang; a rejected line names granular/wet or the bad value."""
    base = "* * young 1e4 poisson 0.3 friction 0.3 damping 0.5 capillary 0.1 1e-3 angle 10 hysteresis no"
    cases = [base] + _coeff_mutations(60)
    rejected = 0
    for k, coeff in enumerate(cases):
        deck = tmp_path / f"f{k}.in"
        deck.write_text(_two_grain_deck(coeff))
        r = run_lmp(deck, cwd=tmp_path, timeout=60)
        assert r.returncode >= 0, f"crashed on: pair_coeff {coeff}"
        if k == 0:
            assert r.returncode == 0, r.stdout[-1000:]     # the unmutated line is valid
        elif r.returncode:
            rejected += 1
            errors = [l for l in (r.stdout + r.stderr).splitlines() if l.startswith("ERROR")]
            assert len(errors) == 1, f"pair_coeff {coeff}: {errors}"
            # ours name the style and keyword; LAMMPS's number parser names the bad value
            assert "granular/wet" in errors[0] or "Expected" in errors[0] \
                or "Floating point number" in errors[0] or "Incorrect args" in errors[0], errors[0]
    assert rejected > len(cases) // 2    # the parser is strict: most mutations are refused


def test_grains_growing_during_a_run_is_an_error():
    """fix adapt on the diameter would outgrow the cutoffs set at the start of the run."""
    lmp = new_lammps()
    for c in ["units lj", "atom_style sphere 1", "comm_modify vel yes",    # 1: radii may change
              "region box block -5 5 -5 5 -5 5", "create_box 1 box",
              "create_atoms 1 single 0 0 0", "create_atoms 1 single 1.5 0 0",
              f"set atom * diameter 1.0 density {DENSITY!r}", "pair_style granular/wet",
              f"pair_coeff * * {GOOD}", "neighbor 0.2 bin", "neigh_modify every 1 delay 0 check no"]:
        lmp.command(c)
    lmp.command("variable d equal 1.0+0.01*step")
    lmp.command("fix grow all adapt 1 atom diameter v_d")
    lmp.command("fix 1 all nve/sphere")
    with pytest.raises(Exception) as e:
        lmp.command("run 20")
    assert "grains must not grow during a run" in str(e.value)
    lmp.close()


@pytest.mark.parametrize("style", ["granular/wet/lifetimes", "granular/wet/ages"])
@pytest.mark.parametrize("args,message", [
    ("10", "expected 'compute ID all {style} NBINS MAX [strain RATE] [since TIME]'"),
    ("0 1.0", "NBINS must be in [1, 1000000], got 0"),
    # a huge count overflowed 2 NBINS and ended in an MPI abort without an ERROR line
    ("2000000000 1.0", "NBINS must be in [1, 1000000], got 2000000000"),
    ("10 -1", "MAX must be finite and > 0, got -1"),
    ("10 1.0 rate 2", "unknown keyword 'rate' (known: strain, since)"),
    ("10 1.0 strain 0", "strain RATE must be > 0, got 0"),
    ("10 1.0 strain", "keyword 'strain' needs a value"),
    ("10 1.0 since 5", "since TIME must not be later than the time now (0), got 5"),
])
def test_age_histogram_arguments_are_checked(style, args, message):
    lmp = new_lammps()
    _box(lmp)
    lmp.command("pair_style granular/wet")
    lmp.command(f"pair_coeff * * {GOOD}")
    with pytest.raises(Exception) as e:
        lmp.command(f"compute h all {style} {args}")
    assert message.format(style=style) in str(e.value)
    lmp.close()


def test_ages_of_a_stateless_pair_style_is_an_error():
    lmp = new_lammps()
    _box(lmp)
    lmp.command("pair_style granular/wet")
    lmp.command("pair_coeff * * young 1e4 poisson 0.3 friction 0")    # dry, frictionless: no pair state
    lmp.command("compute h all granular/wet/ages 10 1.0")
    lmp.command("thermo_style custom step c_h[1]")
    with pytest.raises(Exception) as e:
        lmp.command("run 1")
    assert "keeps no pair state" in str(e.value)
    lmp.close()


@pytest.mark.parametrize("field,value,message", [
    ("poisson", 0.9, "restart file, type pair 1 1: poisson must be in (-1, 0.5), got 0.9"),
    ("young", float("nan"), "restart file, type pair 1 1: young must be finite and > 0, got nan"),
    ("friction", -1.0, "restart file, type pair 1 1: friction must be finite and >= 0"),
    ("max_overlap", float("nan"), "Pair granular/wet restart file: max_overlap must be in (0, 1]"),
    ("law", 7, "capillary law number 7 is not one of this build's (paper, radius or willett)"),
    ("law", -1, "capillary law number -1 is not one of this build's (paper, radius or willett)"),
    ("hysteresis", 5, "hysteresis must be yes or no, got 5"),
    ("viscosity", -1.0, "restart file, type pair 1 1: viscosity must be finite and >= 0, got -1"),
    ("viscosity", 0.01, "viscosity: the smallest gap h_min must be finite and > 0, got 0"),
    ("tangential_damping", -1.0, "tangential_damping must be finite and >= 0, got -1"),
    ("rolling_friction", -1.0, "rolling: the rolling friction MU_R must be finite and >= 0, got -1"),
    ("twisting", 0.5, "corrupt twisting flag 0.5"),
    ("time_order", 3, "time_order must be 1 or 2, got 3"),
    ("max_partners", -3, "max_partners must be >= 1 or none (0), got -3"),
])
def test_corrupt_restart_settings_are_refused_by_name(tmp_path, field, value, message):
    """Every value read from a restart file is checked as the input commands check it: a
    corrupt file must not run, nor crash (a law index out of range read past a table)."""
    import struct

    deck = tmp_path / "w.in"
    deck.write_text(TOUCHING_PAIR_DECK)
    read = tmp_path / "r.in"
    read.write_text("read_restart ${in}\nfix 1 all nve/sphere\nrun 1\n")
    assert run_lmp(deck, {"out": "good.restart"}, cwd=tmp_path).returncode == 0
    raw = (tmp_path / "good.restart").read_bytes()
    # the pair style's record: magic, version, max_partners, max_overlap, time_order, law,
    # then for type pair 1 1: setflag, young poisson friction damping gamma volume angle
    # viscosity min_gap tangential_damping rolling_friction rolling_damping twisting, hysteresis
    # explicit
    layout = "<iiidii i 13d 2i"
    head = struct.pack("<iii", 0x67775754, 7, 0)    # max_partners none
    at = raw.index(head)
    values = list(struct.unpack_from(layout, raw, at))
    names = ["magic", "version", "max_partners", "max_overlap", "time_order", "law", "setflag", "young",
             "poisson", "friction", "damping", "gamma", "volume", "angle", "viscosity", "min_gap",
             "tangential_damping", "rolling_friction", "rolling_damping", "twisting", "hysteresis", "explicit"]
    assert values[names.index("young")] == 1e4 and values[names.index("law")] == 1    # radius
    assert values[names.index("time_order")] == 2
    values[names.index(field)] = value
    bad = raw[:at] + struct.pack(layout, *values) + raw[at + struct.calcsize(layout):]
    (tmp_path / "bad.restart").write_bytes(bad)
    r = run_lmp(read, {"in": "bad.restart"}, cwd=tmp_path)
    assert r.returncode != 0 and r.returncode > 0, r.returncode    # an ERROR, not a signal
    assert message in r.stdout + r.stderr, (r.stdout + r.stderr)[-1500:]


@pytest.mark.parametrize("replacement", ["pair_style lj/cut 1.0\npair_coeff * * 1.0 1.0",
                                         f"pair_style granular/wet\npair_coeff * * {GOOD}"])
def test_computes_survive_a_replaced_pair_style(replacement):
    """A compute kept the pointer of a deleted pair style: dumping it after pair_style was
    replaced crashed (SIGSEGV). Now it looks the style up: an ERROR, or the new style's pairs."""
    lmp = two_grains(f"{GOOD} capillary 0.1 1e-3", 0.999)
    lmp.command("compute p all granular/wet/pairs")
    lmp.command("compute c all granular/wet/coordination")
    lmp.command("thermo_style custom step c_c[1]")
    lmp.command("dump d all local 1 /dev/null c_p[1] c_p[2]")
    lmp.command("run 2")
    for line in replacement.splitlines():
        lmp.command(line)
    if "lj/cut" in replacement:
        with pytest.raises(Exception, match=r"requires pair style granular/wet \(the pair style now is lj/cut\)"):
            lmp.command("run 1")
    else:
        lmp.command("run 1")    # the new style's computes and dump, no crash
    lmp.close()


def test_pair_dump_after_all_grains_are_deleted():
    """The slots of the last run must not be read once its atoms are gone."""
    lmp = two_grains(f"{GOOD} capillary 0.1 1e-3", 0.999)
    lmp.command("compute p all granular/wet/pairs")
    lmp.command("run 2")
    lmp.command("delete_atoms group all")
    with pytest.raises(Exception, match="can only be invoked during a run"):
        lmp.command("write_dump all local /dev/null c_p[1] c_p[2]")
    lmp.close()
