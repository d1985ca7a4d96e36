# Budget "the best this code can do": the finest spacing of the trade-off study, dr = 0.005 m
# (16 times the particles of dr = 0.02 m), at the study's step and PPE tolerance. A d = 0.2 m
# case takes minutes on one thread, a d = 0.4 m case (150 000 particles) about 1.4 h
# (isph.resources' estimate): the 21 cases are most of a day of core time.
# `snakemake -j2 --configfile budgets/best.yaml`. Provisional until `snakemake -j2 tradeoff`
# has measured the front (results/tradeoff_budgets.md, `python -m isph.tradeoff`).
runup:
  dr: 0.005
  dt: 0.001
  ppe_rtol: 1.0e-10   # over the committed runup.ppe_rtol (the Table 2 runs)
scene_defaults:
  ppe: {rtol: 1.0e-10}
