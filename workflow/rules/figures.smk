rule figures:
    input:
        runup="results/runup.nc",
        convergence="results/convergence.nc",
        timestep=expand("results/runs/timestep/dt{dt}.nc", dt=STEPS),
    output:
        expand("results/figures/{fig}.{ext}", fig=FIGURES, ext=["png", "pdf"]),
    params:
        profile_time=config["timestep"]["profile_time"],
    conda:
        "../envs/isph.yaml"
    log:
        "results/logs/figures.log",
    script:
        "../scripts/figures.py"


rule summary:
    input:
        runup="results/runup.nc",
        convergence="results/convergence.nc",
        timestep=expand("results/runs/timestep/dt{dt}.nc", dt=STEPS),
    output:
        "results/summary.md",
    conda:
        "../envs/isph.yaml"
    log:
        "results/logs/summary.log",
    script:
        "../scripts/summary.py"
