"""Bad input exits with status 1, a clear message, and creates nothing (design.md section 4):
deck errors, a missing deck, an output directory that cannot be created or written, a file that
is not a checkpoint, and a deck asking for more memory than the machine has.

Every csph command runs in an empty directory `cwd`; afterwards `cwd` must still be empty (no
default runs/ directory) and the -o directory must not exist.
"""
import os
import shutil
import stat
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import csph_it as it  # noqa: E402

ctx = it.Context()
deck = ctx.deck("sod_tiny.toml")
cwd = ctx.path("cwd")
os.makedirs(cwd)
out = ctx.path("out")


def bad(args, what, *phrases, created=None):
    """csph `args` must exit 1 with 'error:' and every phrase on stderr, creating nothing."""
    t0 = time.time()
    r = ctx.run(args, timeout=60, cwd=cwd)
    ok = ctx.expect_rc(r, 1, what)
    if ok:
        missing = [p for p in ("error",) + phrases if p not in r.stderr]
        ctx.check(not missing, f"{what}: message says {', '.join(repr(p) for p in phrases)}",
                  f"missing {missing} in: {r.stderr.strip()[-1500:]}")
    ctx.check(time.time() - t0 < 30, f"{what}: answered at once")
    left = os.listdir(cwd)
    ctx.check(not left, f"{what}: nothing created in the working directory", f"{left}")
    for p in [out] + ([created] if created else []):
        ctx.check(not os.path.exists(p), f"{what}: {os.path.relpath(p, ctx.work)} not created")
    shutil.rmtree(out, ignore_errors=True)
    for f in os.listdir(cwd):
        shutil.rmtree(os.path.join(cwd, f), ignore_errors=True)


# Deck errors (csph run and csph check).
with open(deck) as f:
    text = f.read()
typo = ctx.path("typo.toml")
with open(typo, "w") as f:
    f.write(text.replace("cfl = 0.3", "cfll = 0.3"))
bad(["run", typo, "-o", out], "unknown key in the deck", "typo.toml", "run.cfll", "unknown key",
    "did you mean 'cfl'")
bad(["check", typo], "csph check of a deck with an unknown key", "unknown key")
bad(["run", deck, "-o", out, "--set", "run.t_ned=1"], "unknown key from --set", "--set run.t_ned",
    "did you mean 't_end'")
bad(["run", deck, "-o", out, "--set", "run.cfl=1.5"], "value out of range", "run.cfl", "1.5")
bad(["run", ctx.path("no_such_deck.toml"), "-o", out], "missing deck", "no_such_deck.toml")
# Errors found on the bodies' points (setup/model.cpp): overlapping bodies, a body clipped away,
# a body reaching behind a symmetry plane that does not clip.
over = ["--set", "bodies.1.shape={box={lo=[0.4,0.0,0.0],hi=[1.0,0.12,0.12]}}"]
bad(["run", deck, "-o", out] + over, "overlapping bodies", "bodies.1: overlaps bodies.0")
bad(["check", deck] + over, "csph check of overlapping bodies", "bodies.1: overlaps bodies.0")
bad(["run", deck, "-o", out, "--set", "bodies.1.clip=[{normal=[-1,0,0],offset=-0.2}]"],
    "a clip that removes the whole body", "bodies.1.clip.0", "removes the whole body")
bad(["run", deck, "-o", out, "--set", "boundaries=[{kind=\"symmetry\",normal=[1,0,0],offset=0.3,"
     "clip=false}]"], "a body behind a symmetry plane with clip = false",
    "bodies.0: reaches behind the symmetry plane of boundaries.0")
r = ctx.run(["run", deck, "--set", "run.cfl=2"], cwd=cwd)
ctx.expect_rc(r, 1, "bad deck without -o")
ctx.check(not os.listdir(cwd), "bad deck without -o: no runs/ directory created")

# Parser limits (toml++ recurses per dotted segment and per bracket: a deep deck must not crash
# it), and files that are not decks.
deep = ctx.path("deep.toml")
with open(deep, "w") as f:
    f.write("a" + ".b" * 30000 + " = 1\n")
bad(["check", deep], "30000 dotted key segments", "deep.toml:1", "dotted segments")
nested = ctx.path("nested.toml")
with open(nested, "w") as f:
    f.write(text + "\n[meta]\ntitle = " + "[" * 5000 + "]" * 5000 + "\n")
bad(["run", nested, "-o", out], "5000 nested arrays", "nested.toml", "nested deeper than 32")
bad(["run", deck, "-o", out, "--set", "a" + ".b" * 40 + "=1"], "a --set key of 41 segments",
    "at most 32")
bad(["run", deck, "-o", out, "--set", "meta.title=" + "[" * 5000], "a --set value nested 5000 deep",
    "nested deeper than 32")
if os.path.exists("/dev/zero"):
    bad(["check", "/dev/zero"], "a device as the deck", "/dev/zero", "not a regular file")
fifo = ctx.path("fifo.toml")
os.mkfifo(fifo)
bad(["check", fifo], "a FIFO as the deck (must not block)", "fifo.toml", "not a regular file")
os.remove(fifo)
bad(["run", deck, "-o", out, "--threads", "100000"], "--threads 100000", "--threads",
    "[0, 4096]")

# Command-line errors.
for args, what in ((["run"], "run without a deck"), (["frobnicate"], "unknown subcommand"),
                   (["run", deck, "--no-such-option"], "unknown option"), ([], "no subcommand")):
    r = ctx.run(args, cwd=cwd)
    ctx.expect_rc(r, 1, what)

# Output directories that cannot be made.
afile = ctx.path("afile")
with open(afile, "w") as f:
    f.write("not a directory\n")
bad(["run", deck, "-o", os.path.join(afile, "run")], "-o under a regular file", "afile",
    "not a directory")
bad(["run", deck, "-o", afile], "-o naming a regular file", "afile", "not a directory")
ctx.check(open(afile).read() == "not a directory\n", "-o under a file: the file is untouched")
bad(["run", deck, "-o", ""], "-o empty", "output directory")
if os.geteuid() != 0:
    ro = ctx.path("readonly")
    os.makedirs(ro)
    os.chmod(ro, stat.S_IRUSR | stat.S_IXUSR)
    bad(["run", deck, "-o", os.path.join(ro, "run")], "-o under a read-only directory",
        "readonly", "cannot be")
    bad(["run", deck, "-o", ro], "-o naming a read-only directory", "readonly", "cannot be")
    ctx.check(os.listdir(ro) == [], "read-only directory left empty")
    os.chmod(ro, stat.S_IRWXU)
else:
    print("skip -o under a read-only directory (running as root, permissions do not apply)")

# Memory: the estimate must fail before anything is allocated, even where the particle count
# overflows a 64-bit integer.
for sp in ("1e-5", "1e-9"):
    bad(["run", deck, "-o", out, "--set", f"bodies.0.spacing={sp}"],
        f"spacing {sp}: more memory than the machine has", "particles", "GiB",
        "Increase the spacing")

# Restart of things that are not checkpoints. A tiny run provides a snapshot and a checkpoint.
good = ctx.path("good")
r = ctx.run(["run", deck, "-o", good, "--threads", "2", "--set", "run.max_steps=1"])
ctx.expect_rc(r, 0, "tiny run for the restart cases")
snap = os.path.join(good, "snapshots", "snap_000000.h5")
ckpt = os.path.join(good, "checkpoints", "ckpt_000001.h5")
garbage = ctx.path("garbage.h5")
with open(garbage, "w") as f:
    f.write("this is not HDF5\n")
bad(["restart", ctx.path("missing.h5"), "-o", out], "restart of a missing file", "missing.h5",
    "does not exist")
bad(["restart", ctx.work, "-o", out], "restart of a directory", "not a file")
bad(["restart", garbage, "-o", out], "restart of a non-HDF5 file", "garbage.h5")
bad(["restart", snap, "-o", out], "restart of a snapshot", "snap_000000.h5", "not a csph checkpoint")
if os.path.isfile(ckpt):
    trunc = ctx.path("truncated.h5")
    with open(ckpt, "rb") as f, open(trunc, "wb") as g:
        g.write(f.read(4096))
    bad(["restart", trunc, "-o", out], "restart of a truncated checkpoint", "truncated.h5")
    loose = ctx.path("loose.h5")
    shutil.copy(ckpt, loose)
    bad(["restart", loose], "restart outside a run directory without -o", "loose.h5", "-o")
    bad(["restart", ckpt, "-o", out, "--set", "run.cfl=7"], "restart with a bad --set", "run.cfl")
    bad(["restart", ckpt, "-o", os.path.join(afile, "x")], "restart with -o under a file",
        "not a directory")
    broken = ctx.path("broken")
    shutil.copytree(good, broken)
    with open(os.path.join(broken, "snapshots.xdmf"), "w") as f:
        f.write("<Xdmf>not a series</Xdmf>\n")
    with open(os.path.join(broken, "log.txt")) as f:
        log_before = f.read()
    bad(["restart", os.path.join(broken, "checkpoints", "ckpt_000001.h5")],
        "in-place restart with a broken snapshots.xdmf", "snapshots.xdmf")
    with open(os.path.join(broken, "log.txt")) as f:
        ctx.check(f.read() == log_before, "broken snapshots.xdmf: log.txt untouched")
    before = sorted(os.listdir(os.path.join(good, "checkpoints")))
    ctx.check(before == ["ckpt_000001.h5"], "failed restarts leave the run directory alone")

# Explosives (issue 10): an unknown burn mode, a programmed-burn explosive no detonator reaches, a
# detonator cut off from the rest of the explosive. The last two are found before the run.
he = """[run]
t_end = 0.01
[materials.he]
library = "pbx9404_shell_paper"
burn = "BURN"
[[bodies]]
material = "he"
shape = { box = { lo = [0, 0, 0], hi = [0.5, 0.5, 0.5] } }
spacing = 0.1
"""
pellet = """[[bodies]]
material = "he"
shape = { box = { lo = [1, 0, 0], hi = [1.2, 0.2, 0.2] } }
spacing = 0.1
[[detonators]]
position = [1.1, 0.1, 0.1]
radius = 0.5
"""
for name, text in (("he_mode", he.replace("BURN", "programed")),
                   ("he_unreached", he.replace("BURN", "programmed")),
                   ("he_pellet", he.replace("BURN", "ignition_growth") + pellet)):
    with open(ctx.path(name + ".toml"), "w") as f:
        f.write(text)
bad(["run", ctx.path("he_mode.toml"), "-o", out], "unknown burn mode", "he_mode.toml:5:",
    "materials.he.burn", "did you mean 'programmed'")
bad(["run", ctx.path("he_unreached.toml"), "-o", out], "programmed burn with no detonator",
    "he_unreached.toml:3 [materials.he]", "125 of its 125 particles are reached by no detonator")
bad(["run", ctx.path("he_pellet.toml"), "-o", out], "detonator cut off from the explosive",
    "detonators.0", "lights 8 explosive particles, which are cut off")

# Errors found only once the particles exist name the deck table (file:line), and errors in a
# table that --set created name the --set argument.
with open(deck) as f:
    text = f.read()
with open(ctx.path("source_outside.toml"), "w") as f:
    f.write(text + "\n[[energy_sources]]\nposition = [5.0, 5.0, 5.0]\nradius = 0.1\nenergy = 1.0\n")
line = text.count("\n") + 2
bad(["run", ctx.path("source_outside.toml"), "-o", out], "energy source outside every body",
    f"source_outside.toml:{line}:1: energy_sources.0", "no particle inside")
with open(ctx.path("probe_nothing.toml"), "w") as f:
    f.write(text + "\n[[probes]]\nname = \"visar\"\nkind = \"interface\"\nmaterial = \"gas\"\n"
            "position = [2.0, 0.06, 0.06]\nnormal = [1.0, 0.0, 0.0]\n")
bad(["run", ctx.path("probe_nothing.toml"), "-o", out], "interface probe that selects nothing",
    f"probe_nothing.toml:{line}:1: probes.2", "probe 'visar' (kind interface)")
bad(["run", deck, "-o", out, "--set", "bodies.2.spacing=0.1"], "a body table created by --set",
    "--set bodies.2.spacing=0.1: bodies.2.material", "missing")
bad(["run", deck, "-o", out, "--set", "energy_sources.0.position=[5,5,5]", "--set",
     "energy_sources.0.radius=0.1", "--set", "energy_sources.0.energy=1"],
    "an energy source created by --set outside every body",
    "--set energy_sources.0.position=[5,5,5]: energy_sources.0", "no particle inside")

sys.exit(it.finish(ctx))
