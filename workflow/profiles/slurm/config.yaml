# A Snakemake profile for a SLURM cluster (snakemake-executor-plugin-slurm):
#   snakemake -s workflow/Snakefile --configfile cohort.yaml --profile workflow/profiles/slurm
# Each job is one sbatch job with the rule's threads (--cpus-per-task), mem_mb and runtime
# (workflow/config.yaml's resources, or the Snakefile's defaults from measured peaks). Set your
# account and partition here or on the command line: --default-resources slurm_account=LAB
# slurm_partition=NAME (or --slurm-no-account where the cluster has no accounts).
executor: slurm
jobs: 50
keep-going: true
rerun-incomplete: true
latency-wait: 60
printshellcmds: true
default-resources:
  mem_mb: 1000
  runtime: 10
#  slurm_account: LAB
#  slurm_partition: NAME
