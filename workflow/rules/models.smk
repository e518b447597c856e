# Ridge and Random Forest on the features of each window T_MAX, and the sweep over windows.
# Uses RESULTS, script_code(), config_sections() and window_ms() from common.smk; logic in
# penetration/learning/models.py.
from penetration.vocabulary import FURTHER_MODEL_KEYS

# Every configured window once (main_window_s included), keyed by its directory's ms number.
MODELS_WINDOW_S_BY_MS = {
    window_ms(float(w)): float(w)
    for w in sorted({*config["features"]["windows_s"], config["features"]["main_window_s"]})
}
MODELS_MAIN_WINDOW_MS = window_ms(config["features"]["main_window_s"])
MODEL_METRICS = [f"{RESULTS}/models/window_{ms:03d}ms/metrics.json" for ms in MODELS_WINDOW_S_BY_MS]


def models_window_s(wildcards):
    """Window (s) of a window_{ms}ms directory; only configured windows have features."""
    ms = int(wildcards.window_ms)
    if ms not in MODELS_WINDOW_S_BY_MS:
        raise ValueError(f"window {ms} ms is not in features.windows_s / main_window_s")
    return MODELS_WINDOW_S_BY_MS[ms]


# The grids of the models beside the paper's two (rule prediction_intervals): not read by the
# paper's fits, so not their rerun triggers.
PAPER_MODELS_OMIT = ["models.n_jobs", *(f"models.{key}" for key in FURTHER_MODEL_KEYS)]


def models_settings(wildcards):
    """The models section minus what cannot change this window's results: n_jobs (the job's
    threads set the worker count), the further models' grids and, away from the main window,
    the subsets (not studied there). Params are rerun triggers, so editing those reruns only
    the jobs they affect."""
    settings = config_sections("models", omit=PAPER_MODELS_OMIT)["models"]
    if int(wildcards.window_ms) != MODELS_MAIN_WINDOW_MS:
        settings.pop("subsets", None)
    return canonical(settings)


def models_subset_modes(wildcards):
    """The feature-subset study (both modes) runs at the main window only: the paper reports it
    there, and a re-tuned subset costs as much as the window's own grid search. Elsewhere
    subsets.csv has its header and no rows."""
    if int(wildcards.window_ms) == MODELS_MAIN_WINDOW_MS:
        return ["fixed_hyperparameters", "retuned"]
    return []


rule fit_models:
    input:
        drops=f"{RESULTS}/dataset/drops.csv",
        features=f"{RESULTS}/dataset/features.csv",
        code=script_code("fit_models"),
    output:
        metrics=f"{RESULTS}/models/window_{{window_ms}}ms/metrics.json",
        predictions=f"{RESULTS}/models/window_{{window_ms}}ms/predictions.csv",
        importances=f"{RESULTS}/models/window_{{window_ms}}ms/importances.csv",
        subsets=f"{RESULTS}/models/window_{{window_ms}}ms/subsets.csv",
    log:
        f"{RESULTS}/logs/models/window_{{window_ms}}ms.log",
    wildcard_constraints:
        window_ms=r"\d{3}",
    threads: config["models"]["n_jobs"]
    resources:
        runtime=120,
        mem_mb=4000,
        cpus_per_task=config["models"]["n_jobs"],
    params:
        models=models_settings,
        window_s=models_window_s,
        subset_modes=models_subset_modes,
    script:
        "../scripts/fit_models.py"


rule sweep_windows:
    input:
        metrics=MODEL_METRICS,
        code=script_code("sweep_windows"),
    output:
        sweep=f"{RESULTS}/models/sweep.csv",
    log:
        f"{RESULTS}/logs/models/sweep.log",
    localrule: True
    script:
        "../scripts/sweep_windows.py"
