# The study of Memarzadeh & Hejazi (2012): the science as literal tables. Runtime settings
# (cores, memory) live in profiles/default/. Validated by workflow/schemas/config.schema.yaml.

# Scene keys shared by every run (see `python -m isph keys`); empty = the paper's scheme.
scene_defaults:
  output_interval: 0.01

# Run-up on steep slopes, Table 2 of the paper, all at dr = 0.02 m and dt = 0.001 s.
# t_end: auto = until the wave has run up and back down (isph.scenes.runup_end_time); with
# stop: receded a run ends earlier, once both run-up measures have fallen below half their peak
# (the same maximum run-up, 6 % fewer steps; benchmarks/savings.py).
runup:
  dr: 0.02
  dt: 0.001
  t_end: auto
  stop: receded
  cases:
    # test, a [m], d [m], slope (vertical:horizontal), particles in the paper's run
    - {test: 1,  a: 0.04, d: 0.4, slope: "1:1",      paper_n_particles: 4619}
    - {test: 2,  a: 0.06, d: 0.4, slope: "1:1",      paper_n_particles: 4789}
    - {test: 3,  a: 0.08, d: 0.4, slope: "1:1",      paper_n_particles: 4959}
    - {test: 4,  a: 0.06, d: 0.2, slope: "1:1",      paper_n_particles: 2899}
    - {test: 5,  a: 0.08, d: 0.2, slope: "1:1",      paper_n_particles: 3059}
    - {test: 6,  a: 0.04, d: 0.4, slope: "2:1",      paper_n_particles: 4414}
    - {test: 7,  a: 0.06, d: 0.4, slope: "2:1",      paper_n_particles: 4564}
    - {test: 8,  a: 0.08, d: 0.4, slope: "2:1",      paper_n_particles: 4714}
    - {test: 9,  a: 0.06, d: 0.2, slope: "2:1",      paper_n_particles: 2564}
    - {test: 10, a: 0.08, d: 0.2, slope: "2:1",      paper_n_particles: 2714}
    - {test: 11, a: 0.04, d: 0.4, slope: "4:1",      paper_n_particles: 3977}
    - {test: 12, a: 0.06, d: 0.4, slope: "4:1",      paper_n_particles: 4127}
    - {test: 13, a: 0.08, d: 0.4, slope: "4:1",      paper_n_particles: 4277}
    - {test: 14, a: 0.04, d: 0.4, slope: "8:1",      paper_n_particles: 3935}
    - {test: 15, a: 0.06, d: 0.4, slope: "8:1",      paper_n_particles: 4085}
    - {test: 16, a: 0.08, d: 0.4, slope: "8:1",      paper_n_particles: 4235}
    - {test: 17, a: 0.04, d: 0.4, slope: "vertical", paper_n_particles: 3883}
    - {test: 18, a: 0.06, d: 0.4, slope: "vertical", paper_n_particles: 4033}
    - {test: 19, a: 0.08, d: 0.4, slope: "vertical", paper_n_particles: 4183}
    - {test: 20, a: 0.06, d: 0.2, slope: "vertical", paper_n_particles: 2447}
    - {test: 21, a: 0.08, d: 0.2, slope: "vertical", paper_n_particles: 2597}

# Particle-spacing convergence (Section 5.1, Fig. 2, Eq. 23): a/d = 0.3 on d = 0.2 m in a flat
# flume. The paper ran 0.02 and 0.01 m; 0.005 m makes the order a fit of three points.
convergence:
  a: 0.06
  d: 0.2
  t_end: 1.0
  dt: 0.001
  spacings: [0.02, 0.01, 0.005]

# Time-step study (Fig. 1): dr = 0.01 m at two fixed steps; the paper's 0.002 s diverged.
timestep:
  a: 0.06
  d: 0.2
  dr: 0.01
  t_end: 1.0
  steps: [0.001, 0.002]
  profile_time: 0.5    # time of the surface-profile comparison of Fig. 1 [s]
