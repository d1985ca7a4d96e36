# Budget "quick look": seconds a run (dr = 0.04 m is 5 particles per depth on d = 0.2 m, 10 on
# d = 0.4 m). For trying a setup or a new case, not for numbers to quote.
# `snakemake -j2 --configfile budgets/quick.yaml` (writes over the study's results/). The
# values are provisional until `snakemake -j2 tradeoff` has measured the front; its budget
# table (results/tradeoff_budgets.md, `python -m isph.tradeoff`) gives their error and cost.
runup:
  dr: 0.04
  dt: 0.002
  ppe_rtol: 1.0e-6    # over the committed runup.ppe_rtol (the Table 2 runs)
scene_defaults:
  ppe: {rtol: 1.0e-6}
