# The lecture's tutorial ("parameter changes such as CM height") on the constant-radius test:
# the shipped sedan's sprung-mass centre at its design height (0.5675 m) and 0.1 m below and
# above it, on every rung. Raising the CG raises the roll moment m ay h' and with it the load
# transfer: more roll, more understeer (the front axle carries 60 % of the roll stiffness) and
# a lower limit.
study_version: 1
name: cg_height
description: |
  Sprung-mass CG height 0.4675 / 0.5675 / 0.6675 m on the 33 m constant-radius test.
deck: sedan
rungs: all

manoeuvres:
  - constant_radius

variations:
  deck:
    body.cg.z: [0.4675, 0.5675, 0.6675]

show: [understeer_gradient_deg_per_g, roll_gradient_deg_per_g, sideslip_gradient_deg_per_g,
       max_ay_g]
