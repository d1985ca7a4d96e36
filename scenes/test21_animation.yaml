# Test 21 of the paper's Table 2 (a = 0.08 m on d = 0.2 m against a vertical wall) with a
# snapshot every 0.04 s, for the README's animation:
#   python -m isph run scenes/test21_animation.yaml -o test21.nc --threads 1
#   python -m isph animate test21.nc -o results/figures/test21.gif
name: "Table 2 test 21"
dr: 0.02
depth: 0.2
wave: {amplitude: 0.08}
structure: vertical
t_end: 1.09         # isph.scenes.runup_end_time: until the wave has run up and back down
dt: 0.001
snapshot_interval: 0.04   # every particle's state every 0.04 s: one frame each
