# One job per figure, each reading only the gathered file it is drawn from (so a fresh clone
# redraws any figure from the committed results; `python -m isph figures` does the same).
rule figure:
    input:
        lambda w: f"results/{FIGURE_SOURCES[w.fig]}",
    output:
        png="results/figures/{fig}.png",
        pdf="results/figures/{fig}.pdf",
    params:
        code=code_hash("figures.py"),
    conda:
        "../envs/isph.yaml"
    log:
        "results/logs/figures/{fig}.log",
    script:
        "../scripts/figures.py"


rule summary:
    input:
        runup="results/runup.nc",
        convergence="results/convergence.nc",
        timestep="results/timestep.nc",
    output:
        "results/summary.md",
    params:
        code=code_hash("summary.py"),
    conda:
        "../envs/isph.yaml"
    log:
        "results/logs/summary.log",
    script:
        "../scripts/summary.py"
