"""Model texts shared by the coupled rotor tests (tests/unit/test_rotor_coupled*.py)."""

JEFFCOTT = """
[model]
name = "jeffcott"

[[disk]]
name = "M"
mass = "1 kg"
polar_inertia = "1e-4 kg*m^2"
transverse_inertia = "1e-6 kg*m^2"

[[disk]]
name = "D"
mass = "10 kg"
polar_inertia = "0.2 kg*m^2"
transverse_inertia = "0.1 kg*m^2"
unbalance = ["{e} m", "10 kg"]

[[disk]]
name = "E"
mass = "1 kg"
transverse_inertia = "1e-6 kg*m^2"

[[beam]]
from = "M"
to = "D"
diameter = "20 mm"
length = "0.5 m"
youngs_modulus = "210 GPa"
shear_modulus = "81 GPa"
density = "1 kg/m^3"
elements = 1

[[beam]]
from = "D"
to = "E"
diameter = "20 mm"
length = "0.5 m"
youngs_modulus = "210 GPa"
shear_modulus = "81 GPa"
density = "1 kg/m^3"
elements = 1

[[bearing]]
at = "M"
stiffness = "1e10 N/m"

[[bearing]]
at = "E"
stiffness = "1e10 N/m"

[[bearing]]
at = "D"
stiffness = "0 N/m"
damping = "{c} N*s/m"

[damping]
type = "rayleigh"
beta = "2e-3 s"

[[scenario]]
name = "steady"
duration = "{T} s"
sample_rate = "1000 Hz"
drive = {{ at = "M", time = ["0 s", "{t_ramp} s"], speed = ["0 rad/s", "{w} rad/s"] }}

[[scenario]]
name = "runup"
duration = "{T} s"
sample_rate = "1000 Hz"
[scenario.drive]
at = "M"
time = ["0 s", "1 s", "{T} s"]
speed = ["0 rad/s", "{w0} rad/s", "{w1} rad/s"]
"""


def jeffcott(e=1e-4, c=178.0, w=89.0, T=2.0, w0=60.0, w1=120.0, t_ramp=0.5) -> str:
    """The Jeffcott rotor's model text (see test_rotor_coupled.py)."""
    return JEFFCOTT.format(e=e, c=c, w=w, T=T, w0=w0, w1=w1, t_ramp=t_ramp)


#: Seed 004's machine (Table 2), shortened for the unit tests: a damper hub disk, two
#: unbalanced, skewed disks between three bearings in housings, the motor; a parallel
#: broadband damper on the hub (ring 1 rubber, ring 2 viscous).
SEED004 = """
[model]
name = "seed004-like"

[[disk]]
name = "TVD"
mass = "1 kg"
polar_inertia = "0.0017 kg*m^2"
transverse_inertia = "0.00083 kg*m^2"

[[disk]]
name = "B1"

[[disk]]
name = "R1"
mass = "6.0788 kg"
polar_inertia = "0.01873 kg*m^2"
transverse_inertia = "0.01018 kg*m^2"
unbalance = ["0.5 mm", "6.0788 kg"]
skew = ["0.5 deg", "0 rad"]

[[disk]]
name = "B2"

[[disk]]
name = "R2"
mass = "4.5525 kg"
polar_inertia = "0.01405 kg*m^2"
transverse_inertia = "0.0075 kg*m^2"
unbalance = ["1 mm", "4.5525 kg"]
skew = ["0.5 deg", "1 rad"]

[[disk]]
name = "MOTOR"
mass = "0.5 kg"
polar_inertia = "0.01 kg*m^2"
transverse_inertia = "0.001 kg*m^2"

[[beam]]
from = "TVD"
to = "B1"
diameter = "12 mm"
length = "24 mm"
material = "steel"
elements = 1

[[beam]]
from = "B1"
to = "R1"
diameter = "12 mm"
length = "72 mm"
material = "steel"
elements = 2
cubic_stiffness = {k3}

[[beam]]
from = "R1"
to = "B2"
diameter = "12 mm"
length = "72 mm"
material = "steel"
elements = 2
cubic_stiffness = {k3}

[[beam]]
from = "B2"
to = "R2"
diameter = "12 mm"
length = "72 mm"
material = "steel"
elements = 2

[[beam]]
from = "R2"
to = "MOTOR"
diameter = "12 mm"
length = "72 mm"
material = "steel"
elements = 2

[[bearing]]
at = "B1"
stiffness = "1e7 N/m"
mass = "1 kg"
housing_stiffness = "1e6 N/m"
housing_damping = "200 N*s/m"
angular_damping = [5.0, 5.0]

[[bearing]]
at = "B2"
stiffness = "1e7 N/m"
mass = "1 kg"
housing_stiffness = "1e6 N/m"
housing_damping = "200 N*s/m"
angular_damping = [5.0, 5.0]

[[bearing]]
at = "MOTOR"
stiffness = "1e7 N/m"
mass = "1 kg"
housing_stiffness = "1e6 N/m"
housing_damping = "200 N*s/m"
angular_damping = [5.0, 5.0]

[[broadband_damper]]
name = "BB"
hub_inertia = 0.0
attach = "TVD"

[[broadband_damper.rings]]
inertia = "0.0034 kg*m^2"
stiffness = "52 N*m/rad"
damping = "0.025 N*m*s/rad"
cubic_stiffness = {kr3}
mass = "0.5 kg"
transverse_inertia = "0.00166 kg*m^2"

[[broadband_damper.rings]]
inertia = "0.0008 kg*m^2"
damping = "0.1 N*m*s/rad"
cubic_damping = {dr3}
mass = "0.4 kg"
transverse_inertia = "0.0004 kg*m^2"

[[scenario]]
name = "start"
duration = "{T} s"
sample_rate = "2000 Hz"
drive = {{ at = "MOTOR", time = ["0 s", "{t_up} s"], speed = ["0 rad/s", "{w} rad/s"] }}

[[scenario]]
name = "free"
duration = "0.01 s"
sample_rate = "1000 Hz"
initial_speed = "{w} rad/s"
"""


def seed004(k3=1e10, kr3=100.0, dr3=0.01, T=0.1, t_up=0.08, w=300.0) -> str:
    """Seed 004's machine as a model text (see SEED004)."""
    return SEED004.format(k3=k3, kr3=kr3, dr3=dr3, T=T, t_up=t_up, w=w)
