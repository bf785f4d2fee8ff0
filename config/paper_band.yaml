# The shear band between walls at nu = 0.80, 2000 disks: one long run at v = 1 over strain 10
# from rest, with 400 frames (40 analysed windows less the transient), so that the band
# width (band_width in steady_timeseries.csv: the distance below the moving wall where the
# mean flow falls to 10 % of the wall speed) can be followed against strain.  Laid over the
# paper config, a study of its own:
#   snakemake --cores 2 --configfile config/paper.yaml config/paper_band.yaml
# Cost model: python -m simulation.cost config/paper.yaml config/paper_band.yaml
study: paper_band
output: {frames: 400}
steady: {nu: [0.80], v_wall: 1.0, strain: 10.0, max_time: 500.0}
sweeps: []
ramp: {enabled: false}
