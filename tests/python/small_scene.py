"""The small scene the hostile-input tests run (40 disks, 41 frames, a fraction of a second)."""


def small_scene(realizations=1, measurements='"temperature", "msd"'):
    return f"""method = "dsmc-homogeneous"
dimension = 2
seed = 3
realizations = {realizations}
measurements = [{measurements}]
[box]
packing_fraction = 0.05
[[species]]
name = "A"
count = 40
mass = 1.0
[restitution]
AA = 0.9
[thermostat]
kind = "white-noise"
xi0_squared = 0.01
[time]
dt = 0.1
equilibration = 1.0
production = 20.0
[output]
interval = 0.5
"""
