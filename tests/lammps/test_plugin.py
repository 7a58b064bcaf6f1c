"""The plugin loads in every way the README promises, and exposes single() and extract()."""

import math
import os
import subprocess
import sys

import pytest

from conftest import LMP, PLUGIN, VENV
from helpers import DENSITY, per_atom, two_grains
from granular_wet.session import lmp_command, wheel_lmp

DECK = """
units lj
atom_style sphere
comm_modify vel yes
region box block -5 5 -5 5 -5 5
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single 0.999 0 0
set atom * diameter 1.0 density {density}
pair_style granular/wet
pair_coeff * * young 1e4 poisson 0.3 friction 0.3 capillary 0.1 1e-3
thermo_style custom step pe
run 0
print "PE=$(pe:%.10g)"
"""


def _pe(out):
    return [l for l in out.splitlines() if l.startswith("PE=")]


@pytest.fixture
def deck(tmp_path):
    p = tmp_path / "in.two"
    p.write_text(DECK.format(density=DENSITY))
    return p


def _env(**extra):
    e = {k: v for k, v in os.environ.items() if k != "LAMMPS_PLUGIN_PATH"}
    e["OMP_NUM_THREADS"] = "1"
    e.update(extra)
    return e


def test_launcher_autoloads_through_entry_point(deck, tmp_path):
    r = subprocess.run(lmp_command(deck, executable=LMP), cwd=tmp_path,
                       env=_env(), capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert f"Loaded 1 plugins from {PLUGIN.parent}" in r.stdout
    assert _pe(r.stdout)


def test_log_cite_lists_the_paper_and_the_package(deck, tmp_path):
    r = subprocess.run(lmp_command(deck, options=("-cite", "cite.txt"), executable=LMP), cwd=tmp_path,
                       env=_env(), capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    cite = (tmp_path / "cite.txt").read_text()
    assert "@Article{Than2017," in cite and "Basic Mechanical Properties of Wet Granular Materials" in cite
    assert "@Misc{GranularWet," in cite


def test_plugin_path_variable(deck, tmp_path):
    env = _env(LAMMPS_PLUGIN_PATH=str(PLUGIN.parent), LD_LIBRARY_PATH=str(VENV / "lib"))
    # the wheel's real binary, bypassing the launcher (and so its entry-point auto-load)
    r = subprocess.run(lmp_command(deck, executable=wheel_lmp()), cwd=tmp_path,
                       env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert _pe(r.stdout)


def test_plugin_load_line_and_mpirun(deck, tmp_path):
    d = tmp_path / "in.load"
    d.write_text(f"plugin load {PLUGIN}\n" + deck.read_text())
    env = _env(LD_LIBRARY_PATH=str(VENV / "lib"))
    r1 = subprocess.run(lmp_command(d, executable=wheel_lmp()), cwd=tmp_path,
                        env=env, capture_output=True, text=True)
    assert r1.returncode == 0, r1.stdout + r1.stderr
    r2 = subprocess.run(lmp_command(d, nprocs=2, executable=LMP),
                        cwd=tmp_path, env=_env(), capture_output=True, text=True)
    assert r2.returncode == 0, r2.stdout + r2.stderr
    assert _pe(r1.stdout) == _pe(r2.stdout) and _pe(r1.stdout)


def test_without_plugin_the_style_is_unknown(deck, tmp_path):
    env = _env(LD_LIBRARY_PATH=str(VENV / "lib"))
    r = subprocess.run(lmp_command(deck, executable=wheel_lmp()), cwd=tmp_path,
                       env=env, capture_output=True, text=True)
    assert r.returncode != 0
    assert "granular/wet" in r.stdout + r.stderr


def test_pair_local_uses_single():
    lmp = two_grains("young 1e4 poisson 0.3 friction 0.3 damping 0 capillary 0.1 1e-3", 0.998)
    lmp.command("compute pl all pair/local dist p1 p3 p8 p9 p10")
    lmp.command("compute s all reduce sum c_pl[1] c_pl[2] c_pl[3] c_pl[4] c_pl[5] c_pl[6] inputs local")
    lmp.command("thermo_style custom step c_s[1]")
    lmp.command("run 1")
    from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR

    vals = list(lmp.numpy.extract_compute("s", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR))
    elastic = (1e4 / 0.91) / 3 * 0.002**1.5
    assert vals[0] == pytest.approx(0.998)
    assert vals[1] == pytest.approx(elastic, rel=1e-12)
    assert vals[2] == pytest.approx(math.pi * 0.1, rel=1e-12)
    assert vals[3] == pytest.approx(-0.002)
    assert vals[4:] == [1.0, 1.0]
    lmp.close()


def test_fix_adapt_switches_capillarity_off():
    """Surface tension through extract(): drying a bonded pair mid-run removes its attraction."""
    lmp = two_grains("young 1e4 poisson 0.3 friction 0.3 damping 0 capillary 0.1 1e-3", 0.999)
    lmp.command("run 1")
    lmp.command("set atom 2 x 1.04")
    lmp.command("run 1")
    assert per_atom(lmp, "f")[0][0] > 0  # bridge pulls grain 1 toward +x
    lmp.command("variable g equal 0.0")
    lmp.command("fix dry all adapt 1 pair granular/wet surface_tension * * v_g")
    lmp.command("run 1")
    assert per_atom(lmp, "f")[0][0] == 0.0
    lmp.close()


def test_pair_write_tabulates_the_first_approach_curve(tmp_path):
    """pair_write goes through single(): Hertz minus F0 in contact, nothing beyond with
    hysteresis, the default (radius) Maugis law with 'hysteresis no'."""
    for hyst in ("yes", "no"):
        lmp = two_grains(f"young 1e4 poisson 0.3 friction 0.3 damping 0 capillary 0.1 1e-3 "
                         f"hysteresis {hyst}", 3.0)
        table = tmp_path / f"t_{hyst}.txt"
        lmp.command(f"pair_write 1 1 3 r 0.99 1.05 {table} GW")
        lmp.close()
        rows = [l.split() for l in table.read_text().splitlines()
                if l.strip() and l.split()[0].isdigit() and len(l.split()) == 4]
        f = {round(float(r[1]), 6): float(r[3]) for r in rows}
        hertz = (1e4 / 0.91) / 3 * 0.01**1.5
        assert f[0.99] == pytest.approx(hertz - math.pi * 0.1, rel=1e-9)  # column = F(r)
        c = 4e-3 / math.pi    # 2V/(pi R), R = a/2
        want = -math.pi * 0.1 * (1 - 1 / math.sqrt(1 + c / 0.05**2)) if hyst == "no" else 0.0
        assert f[1.05] == pytest.approx(want, rel=1e-9, abs=1e-15)


def test_granular_wet_lammps_works_in_a_fresh_interpreter(tmp_path):
    """`import granular_wet; granular_wet.lammps()` in a new Python (no test preload of
    libmpi): the plugin's pair style is there and computes the Hertz force of two grains."""
    code = "\n".join([
        "import granular_wet",
        "lmp = granular_wet.lammps()",
        "for c in ['units lj', 'atom_style sphere', 'boundary f f f', 'region b block -2 3 -2 2 -2 2',",
        "          'create_box 1 b', 'create_atoms 1 single 0 0 0 units box', 'create_atoms 1 single 0.99 0 0 units box',",
        "          'set type 1 diameter 1.0 density 1.0', 'comm_modify vel yes',",
        "          'pair_style granular/wet', 'pair_coeff * * young 1e4 poisson 0.3 friction 0.3 damping 0',",
        "          'run 0']:",
        "    lmp.command(c)",
        "print('FX', lmp.numpy.extract_atom('f')[0][0])",
    ])
    env = {k: v for k, v in os.environ.items() if k not in ("LD_PRELOAD", "LAMMPS_PLUGIN_PATH")}
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    fx = float(r.stdout.split("FX")[-1])
    # Hertz: F = (4/3) E* sqrt(R*) d^1.5, E* = E / (2 (1 - nu^2)), R* = 1/4, d = 0.01; on grain 1, -x
    want = 4 / 3 * 1e4 / (2 * (1 - 0.09)) * 0.5 * 0.01 ** 1.5
    assert fx == pytest.approx(-want, rel=1e-12)


def _block_law_functions(so):
    """{name: disassembly} of every contact_block<...> instantiation in a shared object."""
    text = subprocess.run(["objdump", "-d", "-C", "--no-show-raw-insn", str(so)], check=True,
                          capture_output=True, text=True).stdout
    functions = {}
    for chunk in text.split("\n\n"):
        head = chunk.lstrip().split("\n", 1)[0]
        if "contact_block<" in head and "@plt" not in head:
            functions[head] = chunk
    return functions


def _assert_block_laws_vectorised(binary):
    # The block law must run several contacts per instruction: under GCC's default
    # -ftrapping-math it silently compiled to scalar code, 3x slower (law/vectorise.h), and a
    # select of loads kept it scalar without AVX (law/contact_block.h). Scalar code does its
    # arithmetic with *sd instructions only; a vectorised loop with *pd ones.
    import re

    # Each instantiation has two block loops (parameters shared by the block, or per pair), each
    # with a scalar remainder. With AVX (ymm registers: a 4-lane loop, a 2-lane and a scalar
    # remainder) and both loops vectorised, packed arithmetic outnumbers scalar about 2:1; with
    # one loop scalar (the wet law's shared loop until a branch on p.wet() was made a select, 4x
    # slower: bench/contact_block_speed.cpp) they come out equal. With SSE2 only (2 lanes and a
    # scalar remainder, the generic in-tree build) the same cases give about 1:1 and 1:2.
    packed = re.compile(r"\sv?(mul|add|sub|div|sqrt|fn?m(add|sub)[0-9]*)pd\s")
    scalar_op = re.compile(r"\sv?(mul|add|sub|div|sqrt|fn?m(add|sub)[0-9]*)sd\s")
    functions = _block_law_functions(binary)
    assert len(functions) >= 16, sorted(functions)

    def too_scalar(code):
        n_packed, n_scalar = len(packed.findall(code)), len(scalar_op.findall(code))
        return n_packed < 20 or n_packed < (1.5 if "ymm" in code else 0.75) * n_scalar

    scalar = [f"{name}: {len(packed.findall(code))} packed, {len(scalar_op.findall(code))} scalar"
              for name, code in functions.items() if too_scalar(code)]
    assert not scalar, "block law with a loop compiled without vector arithmetic:\n" + "\n".join(scalar)


def test_every_block_law_of_the_plugin_is_vectorised(plugin):
    _assert_block_laws_vectorised(plugin)


def test_every_block_law_of_an_in_tree_lmp_is_vectorised():
    """The same of the in-tree LAMMPS build of make cluster-check (GRANULAR_WET_LMP)."""
    if "GRANULAR_WET_LMP" not in os.environ:
        pytest.skip("needs GRANULAR_WET_LMP, an lmp built with the package in-tree (make cluster-check)")
    _assert_block_laws_vectorised(LMP)
