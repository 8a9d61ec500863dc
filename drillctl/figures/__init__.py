"""Figures: of one scenario's runs (:mod:`.run`, Figs 4-5, 8-9, 11-12, 14-15), of a sweep
(:mod:`.sweep`, Figs 6, 18, 19a) and of the AR prediction study (:mod:`.ar_prediction`,
Fig 19b). matplotlib is imported only with a submodule."""
