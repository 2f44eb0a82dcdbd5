# Version 4 of the paper-scale campaign at N = 2000: the reference of its stability
# against N (rule study_n_stability of version 4 reads its tables). Given after
# config/paper_scale_v4.yaml, whose sweep, protocol and timesteps it keeps:
#   python3 -m snakemake --cores 2 --keep-going --rerun-incomplete \
#       --configfile config/paper_scale_v4.yaml config/paper_scale_v4_n2000.yaml \
#       --config results_dir=$HOME/results/paper_scale_v4_n2000
# then `snakemake studies` with the same files records its tables in
# campaigns/paper_scale_v4_n2000 (no pages: docs_dir is empty).
sweep:
  N: 2000
studies:
  docs_dir: ""
  record_dir: campaigns/paper_scale_v4_n2000
  previous_versions: []
