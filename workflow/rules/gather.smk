rule gather_runup:
    input:
        runs=expand("results/runs/runup/test{test}.nc", test=CASES),
    output:
        "results/runup.nc",
    params:
        cases=list(CASES.values()),
        config_text=CONFIG_TEXT,
        code=code_hash("gather_runup.py"),
    priority: POSTPROCESS_PRIORITY
    conda:
        "../envs/isph.yaml"
    log:
        "results/logs/gather_runup.log",
    script:
        "../scripts/gather_runup.py"


rule gather_convergence:
    input:
        runs=expand("results/runs/convergence/dr{dr}.nc", dr=SPACINGS),
    output:
        "results/convergence.nc",
    params:
        spacings=list(SPACINGS.values()),
        config_text=CONFIG_TEXT,
        code=code_hash("gather_convergence.py"),
    priority: POSTPROCESS_PRIORITY
    conda:
        "../envs/isph.yaml"
    log:
        "results/logs/gather_convergence.log",
    script:
        "../scripts/gather_convergence.py"


# What Fig. 1 and the summary need of the time-step runs (profiles at profile_time, crest
# series, status), so that both are redrawn from committed files without the per-run files.
# A time-step run that is a convergence run is read from the convergence run's file
# (TIMESTEP_FILES, common.smk).
rule gather_timestep:
    input:
        runs=TIMESTEP_FILES,
    output:
        "results/timestep.nc",
    params:
        steps=list(STEPS.values()),
        profile_time=config["timestep"]["profile_time"],
        config_text=CONFIG_TEXT,
        code=code_hash("gather_timestep.py"),
    priority: POSTPROCESS_PRIORITY
    conda:
        "../envs/isph.yaml"
    log:
        "results/logs/gather_timestep.log",
    script:
        "../scripts/gather_timestep.py"
