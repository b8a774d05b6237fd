# The cohort workflow's settings (workflow/Snakefile; schema: schemas/config.schema.yaml, which
# also gives every default). Override any of them on the command line: --config results=out.

# The subjects table, CSV, one row a subject: subject,segmentation,label_table[,model,body_mass,
# height,labels,map] (schemas/subjects.schema.yaml). Relative paths in it are relative to its folder.
subjects: subjects.csv

# Where the results go: RESULTS/SUBJECT/... per subject, RESULTS/cohort.csv and the figure.
results: results

# The folder holding bsfit, bsinfo, bsfibres, bsrender and bsosim (e.g. build/tools); empty: found
# on PATH.
bin: ""

# Labels to fit when the subjects table gives none: "all", or a list such as "86-89,100".
labels: all

# The muscle map for subjects with an OpenSim model and no map of their own (data/maps/).
map: ""

# N/cm^2 for the personalised models' max_isometric_force.
specific_tension: 60

# More bsfit arguments, e.g. ["--no-branches"].
fit_args: []

# Fibre architecture (bsinfo --architecture --fibres N): fibres traced in each subject's solid file,
# shared out between its labels by volume (each gets at least one when N is at least the number of
# labels); more bsinfo arguments, e.g. ["--specific-tension", "30"] or ["--seeds", "grid"].
architecture_fibres: 1000
architecture_args: []

# The picture of each subject (bsfibres -n N, then bsrender of the solids and those fibres): fibres
# drawn, the view (anterior, posterior, superior, inferior, left, right; lateral and medial are
# refused for solids from label volumes), the size W,H in pixels, more bsrender arguments
# (e.g. ["--color", "PennationAngle:0"]).
picture_fibres: 300
picture_view: anterior
picture_size: "800,600"
picture_args: []

# true: a tool that fails on a subject's data (bsfit refusing every label, an unreadable file)
# is recorded in the cohort table with its message, and the other subjects go on (the job itself
# succeeds). false: the job fails, as Snakemake jobs do (--keep-going runs the other subjects).
record_failures: true

# The cohort table also as Parquet (needs pyarrow in the Python that runs Snakemake).
parquet: true
