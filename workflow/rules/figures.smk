# Stage 5: the paper's figures (PNG and PDF) from the aggregate tables; all in the --report.

# The figures and the tables each is drawn from: STUDY_FIGURES, the registry of
# analysis.figures (each figure declares its tables where it is defined).


rule figure:
    input:
        tables=lambda w: [f"{RESULTS}/tables/{t}.csv" for t in STUDY_FIGURES[w.name].tables],
    output:
        png=report(
            f"{RESULTS}/figures/{{name}}.png",
            # one caption file for all figures (caption paths take no wildcards); its Jinja2
            # text picks the section by {name}, with a generic text for a figure it lacks
            caption="../report/figure.rst",
            category="Figures",
        ),
        pdf=f"{RESULTS}/figures/{{name}}.pdf",
    wildcard_constraints:
        name="|".join(STUDY_FIGURES),
    params:
        inputs=analysis_inputs("figure"),
    log:
        f"{RESULTS}/logs/figures/{{name}}.log",
    script:
        "../scripts/figure.py"


rule docs_figures:
    """Copy a study's PNG figures to docs/figures/<study>/ (not part of `all`):
    `snakemake all docs_figures --cores 2 --configfile config/paper.yaml`."""
    input:
        [f"{RESULTS}/figures/{name}.png" for name in STUDY_FIGURES],
    output:
        [f"docs/figures/{STUDY}/{name}.png" for name in STUDY_FIGURES],
    run:
        import shutil

        for src, dst in zip(input, output):
            shutil.copyfile(src, dst)


rule study_config:
    """The validated config the study ran with (every default filled in), for the record."""
    output:
        f"{RESULTS}/config.json",
    params:
        config=json.dumps(config, sort_keys=True),
    run:
        from analysis.core.rundir import write_json

        write_json(output[0], json.loads(params.config))
