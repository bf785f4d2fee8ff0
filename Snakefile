# Kondic & Behringer granular-temperature study: prepare -> shear/ramp -> analyze -> aggregate -> figures.
# The default config is the quick study; `snakemake --cores 2 --configfile config/paper.yaml` runs the paper scale.
from snakemake.utils import min_version

min_version("9.0")

from simulation.config import validate

configfile: f"{workflow.basedir}/config/config.yaml"

# Fill defaults from workflow/schemas/config.schema.yaml and refuse bad values (naming the key)
# before any rule runs.
_validated = validate(config)
config.clear()
config.update(_validated)

include: "workflow/rules/common.smk"
include: "workflow/rules/prepare.smk"
include: "workflow/rules/shear.smk"
include: "workflow/rules/analyze.smk"
include: "workflow/rules/figures.smk"

report: "workflow/report/workflow.rst"


rule all:
    input:
        all_outputs(),
    default_target: True
