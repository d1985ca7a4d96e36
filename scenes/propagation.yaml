# Section 5.1: a solitary wave of a/d = 0.3 on d = 0.2 m in a flat flume.
dr: 0.02
depth: 0.2
wave: {amplitude: 0.06, velocity: paper}
structure: none
t_end: 1.0
dt: 0.001
snapshots: [0.0, 1.0]
