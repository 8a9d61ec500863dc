# Fig 21 (Section 4.7, SPEC §6 elements): Jx(8 s) of the Section 4.1 case when the simulated
# string's interior is split into m elements while both controllers stay designed on the
# 4-body model, measured at 1/3 and 2/3 of the string (drillctl.plant.refined, docs/model.md).
# The paper does not say how the shaft is discretised nor how "inversely proportional to the
# number of elements" sums up: two readings x two weightings of the interior's Q entries,
# m = 1..11 as the paper and up to 30 to show where the curve goes. m = 1 is the 4-body model.
kind: sweep
name: fig21_elements
description: "Fig 21: Jx(8 s) vs the number of elements of the simulated string (4.1 case)"
base: ../single_friction.yaml
seed: 20190421
set:
  plant.kind: refined_chain
grid:
  - {name: elements, path: plant.elements, values: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 15, 20, 30]}
zip:
  - axes:
      - {name: variant, values: ["segments, Q/m", "segments, Q normalised", "shaft, Q/m", "shaft, Q normalised"]}
      - {name: reading, path: plant.reading, values: [segments, segments, shaft, shaft]}
      - {name: interior_q, path: plant.interior_q, values: [per_element, normalised, per_element, normalised]}
plots:
  - kind: line
    x: elements
    y: Jx
    hue: variant
    controllers: [adaptive]
    file: fig21.png
    title: "Fig 21: adaptive LQR, Jx(8 s) vs elements of the simulated string"
    xlabel: "elements m of the interior string"
    ylabel: "$J_x$(8 s) (44) [rad$^2$ s + rad$^2$/s], interior entries of Q scaled"
