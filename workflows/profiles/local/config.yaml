# Snakemake profile for this machine: two cores, one run per core.
#   snakemake -s workflows/stability/Snakefile --profile workflows/profiles/local
cores: 2
rerun-incomplete: true
keep-going: true
printshellcmds: true
