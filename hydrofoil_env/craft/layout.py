"""Index constants of the core's per-craft arrays (re-exported by :mod:`hydrofoil_env.sim.state`).

State ``x`` (NX = 16 + NS, 16 + 2 NS with the Sears lift filter, 16 + 4 NS with Sears and Theodorsen; + 4 with
the downwash delay): eta = [x, y, z, phi, theta, psi]
(NED position [m], Euler angles [rad]), nu = [u, v, w, p, q, r] (body velocities [m/s, rad/s]), the
four actuator positions [rad] (port flap, starboard flap, single-foil flap, rudder) and the
unsteady-lift states: NS strip C_L of the first-order lag (inert, xdot = 0, when the lag is off),
or with ``HydroParams.unsteady_lift="sears"`` the slow lagged angle [rad] of strip k at
I_LIFT + k and its fast lagged angle [rad] at I_LIFT + NS + k (:mod:`hydrofoil_env.craft.unsteady`);
or with ``"theodorsen_sears"`` the Sears pair of strip k's gust angle at I_LIFT + k and I_LIFT + NS + k
and the Theodorsen pair of its motion angle at I_LIFT + 2 NS + k and I_LIFT + 3 NS + k [rad];
then, with ``HydroParams.downwash_delay``, the 4 states of the downwash delay (``DELAY_A``) [rad].

Command ``u`` (5): the four actuator commands [rad] and the throttle [0, 1].

Flags ``aux`` (NA = 25 + NS), discrete, updated once per step (never inside RK4 stages): strut
ventilated (3), foil broached now (3: any strip out of the water), broach events per foil (3),
hull contact now, hull contact events, actuator saturated now (4), saturated-step counts (4),
strut ventilation events (3), strip ventilation events per foil (3), strip ventilated (NS).

Diagnostics ``diag`` (ND = 43 + 2 NS): force/moment [N, N m] about the CG from foils, struts,
hull and (thrust + air) (4 x 6), thrust [N], strut wetted depth [m] (3) and side force [N] (3),
keel clearance [m] (min over stations of the height of the keel above the local surface),
11 sensor channels (see ``SENSOR_NAMES``), strip submergence [m] (NS), strip C_L (NS).
"""

from __future__ import annotations

IX, IY, IZ, IPHI, ITHETA, IPSI, IU, IV, IW, IP, IQ, IR = range(12)
I_DELTA = 12
I_LIFT = 16
N_FIXED_STATE = 16
STATE_NAMES = ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
               "delta_port", "delta_stbd", "delta_single", "delta_rudder")

C_PORT, C_STBD, C_SINGLE, C_RUDDER, C_THROTTLE = range(5)
N_CMD = 5
COMMAND_NAMES = ("delta_port", "delta_stbd", "delta_single", "delta_rudder", "throttle")

A_STRUT_VENT = 0
A_BROACH_NOW = 3
A_BROACH_COUNT = 6
A_HULL_NOW = 9
A_HULL_COUNT = 10
A_SAT_NOW = 11
A_SAT_COUNT = 15
A_STRUT_VENT_COUNT = 19
A_STRIP_VENT_COUNT = 22
A_STRIP_VENT = 25
N_FIXED_AUX = 25

D_TAU_FOIL = 0
D_TAU_STRUT = 6
D_TAU_HULL = 12
D_TAU_OTHER = 18
D_THRUST = 24
D_STRUT_HWET = 25
D_STRUT_Y = 28
D_KEEL_CLEAR = 31
D_SENS = 32
D_STRIP_H = 43
N_FIXED_DIAG = 43

SENSOR_NAMES = ("phi", "theta", "p", "q", "r", "az_cg", "az_steering", "az_fwd", "az_aft",
                "bow_height", "speed")
N_SENS = 11

# scratch ``work`` (n_work(NS),) written by every derivative evaluation (read by the once-per-step flag
# update): strip k's submergence [m] at W_H + k and effective angle of attack [rad] at NS + k, then,
# after the 2 NS strip entries, strut s's effective sideslip [rad] at 2 NS + W_STRUT_BETA + s and wetted
# depth [m] at 2 NS + W_STRUT_HWET + s, and the largest keel immersion [m] at 2 NS + W_KEEL
W_H = 0
W_STRUT_BETA = 0
W_STRUT_HWET = 3
W_KEEL = 6
N_FIXED_WORK = 7


def n_state(ns: int, lift_states: int = 1, delay_states: int = 0) -> int:
    """State length for NS strips.

    ``lift_states`` unsteady-lift states per strip (2: the Sears filter, 4: Sears and Theodorsen), then
    ``delay_states`` downwash-delay states (4 with ``HydroParams.downwash_delay``).
    """
    return N_FIXED_STATE + lift_states * ns + delay_states


def n_aux(ns: int) -> int:
    """Flag-array length for NS strips."""
    return N_FIXED_AUX + ns


def n_diag(ns: int) -> int:
    """Diagnostics length for NS strips."""
    return N_FIXED_DIAG + 2 * ns


def n_work(ns: int) -> int:
    """Scratch length for NS strips."""
    return 2 * ns + N_FIXED_WORK
