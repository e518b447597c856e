"""Snakemake adapter of rule fit_models: fit Ridge and Random Forest on one window's features.

Logic lives in penetration.models; this file only maps Snakemake's inputs, params, threads and
outputs onto it.
"""
from penetration import models
from penetration.runtime import logged

with logged(snakemake.log[0]) as log:  # noqa: F821 - injected by Snakemake
    models_config = dict(snakemake.params.models)  # noqa: F821
    # The cores Snakemake granted this job (fewer than n_jobs under a smaller --cores).
    models_config["n_jobs"] = snakemake.threads  # noqa: F821
    window_s = float(snakemake.params.window_s)  # noqa: F821
    log.info("fitting window %.4f s with %d worker(s), subset modes %s", window_s,
             models_config["n_jobs"], list(snakemake.params.subset_modes))  # noqa: F821
    fit = models.fit_window(
        models.read_drops(snakemake.input.drops),  # noqa: F821
        models.read_features(snakemake.input.features),  # noqa: F821
        window_s,
        models_config,
        subset_modes=list(snakemake.params.subset_modes),  # noqa: F821
    )
    models.write_window_fit(
        fit,
        metrics=snakemake.output.metrics,  # noqa: F821
        predictions=snakemake.output.predictions,  # noqa: F821
        importances=snakemake.output.importances,  # noqa: F821
        subsets=snakemake.output.subsets,  # noqa: F821
    )
    for name, scores in fit.metrics["models"].items():
        log.info("%s: best %s, CV R2 %.4f, test R2 %.4f, test MAE %.2f mm", name,
                 scores["best_params"], scores["cv_r2_mean"], scores["test_r2"],
                 scores["test_mae_m"] * 1000)
