// The seed decks of tests/unit/deck_corpus/*.toml as raw strings (test_deck.cpp includes this;
// the DeckCorpus.FilesMatchEmbedded test keeps them identical to the .toml files).
// Regenerate after editing a .toml: see the comment at the top of test_deck.cpp.
// clang-format off
{"full.toml", R"deck(# Every section and nearly every key of the deck (docs/deck.md).
[meta]
title = "Corpus: every section"
reference = "docs/deck.md"

[run]
t_end = 2.5
cfl = 0.25
kernel = "cubic_spline"
riemann = "acoustic"
h_factor = 1.5
neighbor_skin = 0.2
dt_initial = 1e-4
dt_max = 0.1
dt_growth = 1.1
density_change = 0.02
max_steps = 100000
threads = 4

[output]
snapshot_times = [2.0, 0.5, 1]
snapshot_every = 0.25
checkpoint_every = 1.0
checkpoint_every_minutes = 30
progress_every_seconds = 5.0
final_snapshot = false

[materials.lead]
library = "pb_shell_paper"
gruneisen_q = 1.0

[materials.gas]
eos = "ideal_gas"
rho0 = 0.001
gamma = 1.4

[materials.cu]
library = "cu_ofhc"
eos = "mie_gruneisen"
c_floor = 0.2

[[bodies]]
material = "lead"
shape = { box = { lo = [0, 0, 0], hi = [1.0, 2.0, 3.0] } }
spacing = 0.1
lattice = "fcc"
velocity = [0.5, 0, -0.25]
density = 11.4

[[bodies]]
material = "gas"
shape = { sphere = { center = [5, 5, 5], radius = 1.5 } }
spacing = 0.2
pressure = 1e-4

[[bodies]]
material = "cu"
shape = { spherical_shell = { center = [0, 0, 0], inner = 3, outer = 3.5 } }
spacing = 0.05
radial_velocity = -1.0
radial_center = [0.1, 0, 0]
specific_energy = 0.0

[[bodies]]
material = "cu"
spacing = 0.1
[bodies.shape.cylinder]
center = [10, 0, 0]
radius = 0.5
axis = [0, 2, 0]
length = 4

[[boundaries]]
kind = "symmetry"
normal = [1, 1, 0]
offset = 0.5

[[boundaries]]
kind = "periodic"
axis = "z"
lo = -4
hi = 7

[[energy_sources]]
position = [5, 5, 5]
radius = 0.3
energy = 2.0

[[probes]]
name = "centre"
position = [5, 5, 5]
fields = ["pressure", "density", "velocity"]
every = 0.01

[[probes]]
kind = "tracer"
position = [0.5, 0.5, 0.5]
)deck"},
{"shell.toml", R"deck(# A spherical shell of lead on plexiglass, in the spirit of the shell-paper setups.
[meta]
title = "Spherical shell"

[run]
t_end = 40.0   # us
cfl = 0.3
kernel = "wendland_c2"

[output]
snapshot_times = [32.4, 36.5]
snapshot_every = 2.0
checkpoint_every_minutes = 15

[materials.lead]
library = "pb_shell_paper"

[materials.pmma]
library = "pmma_shell_paper"

[[bodies]]
material = "lead"
shape = { spherical_shell = { center = [0.0, 0.0, 0.0], inner = 35.0, outer = 40.0 } }
spacing = 0.5
radial_velocity = -0.5

[[bodies]]
material = "pmma"
shape = { sphere = { center = [0.0, 0.0, 0.0], radius = 35.0 } }
spacing = 0.5

[[boundaries]]
kind = "symmetry"
normal = [1.0, 0.0, 0.0]

[[probes]]
kind = "tracer"
position = [0.0, -40.0, 0.0]
fields = ["velocity", "pressure"]
)deck"},
{"sedov.toml", R"deck(# Sedov blast in an octant with three symmetry planes.
[run]
t_end = 0.05
max_steps = 5000

[materials.gas]
library = "ideal_gas_1.4"

[[bodies]]
material = "gas"
shape = { box = { lo = [0, 0, 0], hi = [1, 1, 1] } }
spacing = 0.02
specific_energy = 1e-5

[[boundaries]]
kind = "symmetry"
normal = [1, 0, 0]

[[boundaries]]
kind = "symmetry"
normal = [0, 1, 0]

[[boundaries]]
kind = "symmetry"
normal = [0, 0, 1]

[[energy_sources]]
position = [0, 0, 0]
radius = 0.05
energy = 1.0
)deck"},
{"sod.toml", R"deck(# Sod shock tube along x, periodic in y and z.
[run]
t_end = 0.2
riemann = "acoustic"

[output]
final_snapshot = true

[materials.left]
library = "ideal_gas_1.4"

[materials.right]
eos = "ideal_gas"
rho0 = 0.125
gamma = 1.4

[[bodies]]
material = "left"
shape = { box = { lo = [-0.5, 0, 0], hi = [0, 0.05, 0.05] } }
spacing = 0.005
pressure = 1.0

[[bodies]]
material = "right"
shape = { box = { lo = [0, 0, 0], hi = [0.5, 0.05, 0.05] } }
spacing = 0.01
pressure = 0.1

[[boundaries]]
kind = "periodic"
axis = "y"
lo = 0
hi = 0.05

[[boundaries]]
kind = "periodic"
axis = "z"
lo = 0
hi = 0.05
)deck"},
// clang-format on
