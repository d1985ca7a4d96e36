rule gather_runup:
    input:
        runs=expand("results/runs/runup/test{test}.nc", test=CASES),
    output:
        "results/runup.nc",
    params:
        cases=list(CASES.values()),
        config_text=CONFIG_TEXT,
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
    conda:
        "../envs/isph.yaml"
    log:
        "results/logs/gather_convergence.log",
    script:
        "../scripts/gather_convergence.py"
