# One simulation job per run. Each job is one Numba thread: two jobs on two cores beat one job
# on two threads (see benchmarks/), and oversubscribed Numba pools slow down tenfold. Memory
# and runtime scale with the run's particle count (common.smk), for a cluster's scheduler.
# Each run checkpoints to OUTPUT.restart every `checkpoint_every_s` s of wall time (config,
# default 60) and resumes from it when the job starts again (scripts/run_scene.py). The
# restart file is deliberately not an output: Snakemake deletes an incomplete job's outputs,
# and would delete the very file the rerun resumes from.


rule runup_case:
    output:
        "results/runs/runup/test{test}.nc",
    params:
        scene=lambda w: runup_scene(CASES[w.test], config["runup"], DEFAULTS),
        solver=SOLVER,
    threads: 1
    priority: lambda w: work_priority(runup_scene(CASES[w.test], config["runup"], DEFAULTS))
    resources:
        mem_mb=lambda w: mem_mb(runup_scene(CASES[w.test], config["runup"], DEFAULTS)),
        runtime=lambda w: runtime_min(runup_scene(CASES[w.test], config["runup"], DEFAULTS)),
    conda:
        "../envs/isph.yaml"
    log:
        "results/logs/runup/test{test}.log",
    benchmark:
        "results/benchmarks/runup/test{test}.tsv"
    script:
        "../scripts/run_scene.py"


rule convergence_run:
    output:
        "results/runs/convergence/dr{dr}.nc",
    params:
        scene=lambda w: CONVERGENCE_RUNS[w.dr],
        solver=SOLVER,
    threads: 1
    priority: lambda w: work_priority(CONVERGENCE_RUNS[w.dr])
    resources:
        mem_mb=lambda w: mem_mb(CONVERGENCE_RUNS[w.dr]),
        runtime=lambda w: runtime_min(
            CONVERGENCE_RUNS[w.dr]
        ),
    conda:
        "../envs/isph.yaml"
    log:
        "results/logs/convergence/dr{dr}.log",
    benchmark:
        "results/benchmarks/convergence/dr{dr}.tsv"
    script:
        "../scripts/run_scene.py"


rule timestep_run:
    output:
        "results/runs/timestep/dt{dt}.nc",
    params:
        scene=lambda w: timestep_scene(STEPS[w.dt], config["timestep"], DEFAULTS),
        solver=SOLVER,
    threads: 1
    priority: lambda w: work_priority(timestep_scene(STEPS[w.dt], config["timestep"], DEFAULTS))
    resources:
        mem_mb=lambda w: mem_mb(timestep_scene(STEPS[w.dt], config["timestep"], DEFAULTS)),
        runtime=lambda w: runtime_min(timestep_scene(STEPS[w.dt], config["timestep"], DEFAULTS)),
    conda:
        "../envs/isph.yaml"
    log:
        "results/logs/timestep/dt{dt}.log",
    benchmark:
        "results/benchmarks/timestep/dt{dt}.tsv"
    script:
        "../scripts/run_scene.py"
