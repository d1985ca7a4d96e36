"""Draw the paper's figures 1, 2, 4 and 6 from the gathered results."""
import sys

from pathlib import Path

from isph import plots
from isph.io import read_netcdf

sm = snakemake  # noqa: F821 (injected by Snakemake)
out = Path(sm.output[0]).parent
with open(sm.log[0], "w") as log:
    sys.stderr = log  # a failure's traceback goes to the rule's log
    plots.fig1(sm.input.timestep, out / "fig1", sm.params.profile_time)
    conv = read_netcdf(sm.input.convergence)
    plots.fig2(conv, out / "fig2")
    runup = read_netcdf(sm.input.runup)
    plots.fig4(runup, out / "fig4")
    plots.fig6(runup, out / "fig6")
    log.write("figures written to %s\n" % out)
