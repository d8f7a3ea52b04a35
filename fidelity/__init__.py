"""fidelity-ladder core: deck, derived parameters, runner, results, metrics, report, CLI."""
