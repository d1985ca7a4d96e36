# Runtime settings for a local run (the science is in config.yaml).
cores: 2
printshellcmds: true
rerun-incomplete: true
keep-going: true
show-failed-logs: true
