# Sea state 3 (Bales 1983: Hs 0.88 m, most probable Tp 7.5 s) with a moderate breeze and
# a light current, from the same directions as env-ss5.yaml and env-ss6.yaml.
kind: environment
name: sea state 3
seed: 3
wind:
  speed: 8                 # U10 [m/s]
  direction_deg: 20        # from the north-north-east
  gust: davenport
  harmonics: 200
current:
  speed: 0.3
  direction_deg: 200       # flowing towards the south-south-west
waves:
  spectrum: jonswap
  sea_state: 3
  direction_deg: 200       # travelling towards the south-south-west
  spreading: cos2
  frequencies: 30
  directions: 12
