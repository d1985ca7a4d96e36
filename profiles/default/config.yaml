# Runtime settings for a local run (the science is in config.yaml).
cores: 2
printshellcmds: true
rerun-incomplete: true
keep-going: true
show-failed-logs: true
# Rerun a job when its inputs are newer, its params (scene, solver and script hashes), its set
# of inputs or its software changed; not when a script file's mtime is newer than the output,
# which in a fresh clone is true of every rule (git writes workflow/ after results/) and would
# rerun the whole study to redraw a figure. The code hash in params stands in for it.
rerun-triggers: [mtime, params, input, software-env]
