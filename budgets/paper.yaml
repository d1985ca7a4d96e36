# Budget "the paper's accuracy": the paper's spacing dr = 0.02 m, where it reports a mean
# crest error of 10.7 %; this code is below that at dt = 0.001 s, so the step is doubled and
# the PPE tolerance loosened while the crest error stays near the paper's.
# `snakemake -j2 --configfile budgets/paper.yaml`. Provisional until `snakemake -j2 tradeoff`
# has measured the front (results/tradeoff_budgets.md, `python -m isph.tradeoff`).
runup:
  dr: 0.02
  dt: 0.002
  ppe_rtol: 1.0e-6    # over the committed runup.ppe_rtol (the Table 2 runs)
scene_defaults:
  ppe: {rtol: 1.0e-6}
