# One simple planetary stage as a two-speed range box: sun in, carrier out.
#   low   1 + k = 1 + 78/30 = 3.6    (ring held by the brake)
#   high  1                          (the clutch locks sun and ring: the set turns as a block)
# The 30/78 teeth are those of the Toyota Prius power-split set (Mashadi & Crolla ch. 7), used here only
# as a familiar pair; planets (78 - 30) / 2 = 24 teeth, (30 + 78) / 4 = 27: four planets fit.
name: Simple planetary two-speed
shafts: [input, ring, output]
input: input
output: output
stages:
  set: {type: simple, sun_teeth: 30, ring_teeth: 78, sun: input, ring: ring, carrier: output}
elements:
  ring_brake: {type: brake, shaft: ring}
  lock_clutch: {type: clutch, shafts: [input, ring]}
gears:
  low: [ring_brake]
  high: [lock_clutch]
