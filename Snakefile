# Kondic & Behringer granular-temperature study: prepare -> shear/ramp -> analyze -> aggregate -> figures.
# The default config is the quick study; `snakemake --cores 2 --configfile config/paper.yaml` runs the paper scale.
from snakemake.utils import min_version

min_version("9.0")

from snakemake.exceptions import WorkflowError

from simulation.config import read_config_file, validate

# The quick study is the default. A study given with --configfile is used *alone*: Snakemake
# would otherwise lay it over the default file, and every key the study leaves out would
# silently come from the quick study instead of the schema's defaults.
if not workflow.overwrite_configfiles:
    workflow.configfile(f"{workflow.basedir}/config/config.yaml")

# Every config file read again strictly (naming the file: empty, not a mapping, a key given
# twice, which Snakemake's loader keeps silently), then defaults from
# workflow/schemas/config.schema.yaml and every bad value refused (naming the key) before any
# rule runs.
for _file in workflow.overwrite_configfiles or [f"{workflow.basedir}/config/config.yaml"]:
    read_config_file(_file)
_validated = validate(config)
config.clear()
config.update(_validated)

include: "workflow/rules/common.smk"
include: "workflow/rules/prepare.smk"
include: "workflow/rules/shear.smk"
include: "workflow/rules/analyze.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/snapshots.smk"

report: "workflow/report/workflow.rst"


onstart:
    # What the whole study costs by the cost model (simulation.cost), before a job runs: a user
    # sees what a config asks for before waiting on it. A cluster executor has no core count.
    try:
        _cores = workflow.cores
    except WorkflowError:
        _cores = None
    estimate = cost.estimate_text(
        cost.run_costs(config), cost.default_throughput(config), cores=_cores
    )
    print(f"cost model, whole study: {estimate}")


rule all:
    input:
        all_outputs(),
    default_target: True
