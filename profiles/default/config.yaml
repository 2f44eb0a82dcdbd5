# The workflow profile: Snakemake >= 8 reads profiles/default next to the Snakefile by
# itself (also with --snakefile/--directory), so a plain `snakemake --cores 2` uses it.
# An interrupted campaign (Ctrl-C, kill, time-out) continues where it stopped when run
# again: incomplete jobs rerun, and a packing resumes LAMMPS from its last checkpoint
# (analysis/steps/packing.py), giving the same packing as an uninterrupted run.
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
# What makes a finished job rerun: a newer input file, changed params (the physics enters the
# rules through params:), a changed set of inputs or software environment. Not Snakemake's
# "code" trigger: it compares the dates of the rules' script files, which a fresh clone sets
# to now, so that resuming a campaign from a new checkout would rerun every job. The
# scripts are one-call wrappers; what they call (analysis/) is not tracked by Snakemake in
# any case. The LAMMPS deck is tracked by its text (analysis.steps.packing.deck_stamp).
rerun-triggers: [mtime, params, input, software-env]
