# One job per figure, each reading only the gathered file it is drawn from (so a fresh clone
# redraws any figure from the committed results; `python -m isph figures` does the same).
rule figure:
    input:
        lambda w: f"results/{FIGURE_SOURCES[w.fig]}",
    output:
        png=report(
            "results/figures/{fig}.png",
            caption="../report/figure.rst",
            category="Figures",
            labels={"figure": "{fig}"},
        ),
        pdf="results/figures/{fig}.pdf",
    params:
        code=code_hash("figures.py"),
    priority: POSTPROCESS_PRIORITY
    conda:
        "../envs/isph.yaml"
    log:
        "results/logs/figures/{fig}.log",
    script:
        "../scripts/figures.py"


# The study's tables as CSV, and as HTML for the report (`snakemake --report results/report.html`).
rule table:
    input:
        runup="results/runup.nc",
        convergence="results/convergence.nc",
        timestep="results/timestep.nc",
    output:
        csv="results/tables/{table}.csv",
        html=report(
            "results/tables/{table}.html",
            caption="../report/table.rst",
            category="Tables",
            labels={"table": "{table}"},
        ),
    params:
        code=code_hash("tables.py"),
    priority: POSTPROCESS_PRIORITY
    conda:
        "../envs/isph.yaml"
    log:
        "results/logs/tables/{table}.log",
    script:
        "../scripts/tables.py"


rule summary:
    input:
        runup="results/runup.nc",
        convergence="results/convergence.nc",
        timestep="results/timestep.nc",
    output:
        "results/summary.md",
    params:
        code=code_hash("summary.py"),
    priority: POSTPROCESS_PRIORITY
    conda:
        "../envs/isph.yaml"
    log:
        "results/logs/summary.log",
    script:
        "../scripts/summary.py"
