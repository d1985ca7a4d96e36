"""Run one scene of the study: snakemake.params.scene -> snakemake.output[0]."""
from isph.simulation import run_to_file

import sys

with open(snakemake.log[0], "w") as log:  # noqa: F821 (snakemake is injected)
    sys.stderr = log  # a failure's traceback goes to the rule's log
    run_to_file(snakemake.params.scene, snakemake.output[0], threads=snakemake.threads, log=log)  # noqa: F821
