import subprocess, sys
sys.path.insert(0,'.')
exec(open('gen.py').read())
def actuators(eo):
    veh = "Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec"+(", Engine-9 Out" if eo else "")
    s = ""
    if not eo:
        s += """ACTUATOR MODEL ......
Actuator 2nd Order
! one gimbal (pitch and yaw) of an engine: 3.5 Hz, zeta 0.7, load torque through the nozzle inertia
Actuator Kind                                        : Gimbal-2nd-Order
Bandwidth, Unit (Hz or rad/s), Damping zeta          : 3.5 Hz 0.7
Nozzle Inertia about Gimbal (slug-ft^2), 0 = no TL   : 7600.
Engines (numbers or ranges)                          : 1
--------------------------------------------------------------------------------
ACTUATOR MODEL ......
Throttle Actuators
! first-order throttle control of the six booster engines, 8 rad/s
Actuator Kind                                        : Throttle-1st-Order
Bandwidth, Unit (Hz or rad/s)                        : 8 rad/s
Engines (numbers or ranges)                          : 4-9
--------------------------------------------------------------------------------
"""
    s += """ACTUATOR MODEL ......
Combined Actuator TVC and Throttle Control Actuators
! 9 pitch + 9 yaw gimbal actuators (2nd order, 3.5 Hz, with load-torque inputs) and 6 throttle
! actuators (8 rad/s): 42 inputs (24 commands, 18 load torques), 42 outputs, 42 states
Actuator Kind                                        : Combined
Vehicle Title                                        : %s
Gimbal Actuators Order, Bandwidth, Unit, Damping     : 2  3.5 Hz  0.7
Throttle Actuators Bandwidth, Unit                   : 8 rad/s
Load-Torque Inputs (Yes/No)                          : Yes
--------------------------------------------------------------------------------
""" % veh
    return s
def mixing(eo):
    veh = "Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec"+(", Engine-9 Out" if eo else "")
    name = "ThVC_eo" if eo else "ThVC"
    return """MIXING LOGIC MATRIX ......
%s Mixing Logic, Max-Q
! roll, pitch and yaw acceleration demands -> 9 pitch + 9 yaw deflections + 6 throttles (24 x 3)
Vehicle Title                                   : %s
Controlled Directions (Roll Pitch Yaw Ax Ay Az) : Roll Pitch Yaw
Failed Engines (none = 0)                       : %s
Output Matrix Name                              : %s
--------------------------------------------------------------------------------
""" % (name, veh, "9" if eo else "0", name)
def analysis(eo):
    sfx = ", Engine-9 Out" if eo else ""
    return """FREQUENCY CONTROL ANALYSIS ......
Stability Analysis%s
! each axis with its loop opened at the FCS output (DP/DQ/DR_tvc), the other two closed
Configuration Name                        : %s
Open-Loop System                          : Open-Loop System%s
Loop Closure (Positive: u=+y, Negative)   : Positive
Loop Names                                : Roll Pitch Yaw
Closed-Loop System                        : Closed-Loop Simulation%s
Singular Values, Gust to Alpha and Beta   : inputs gust outputs alpha beta
Singular Values, Attitude Command         : inputs phi_cmd theta_cmd psi_cmd outputs phi theta psi
Frequency Range Wmin Wmax (rad/s), Points : 1.0E-4  316.2278  25000
--------------------------------------------------------------------------------
""" % (sfx, "Engine 9 out (8 engines)" if eo else "Nominal (9 engines)", sfx, sfx)
def convert(eo):
    sfx = ", Engine-9 Out" if eo else ""
    veh = "Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec"+sfx
    if eo:
        items=[("System Title",veh,"vehicle_eo.m"),("Matrix Name","ThVC_eo","ThVC_eo.mat"),
               ("System Title","Open-Loop System"+sfx,"openloop_eo.m"),("System Title","Closed-Loop Simulation"+sfx,"closedloop_eo.m")]
    else:
        items=[("System Title",veh,"vehicle.m"),("Matrix Name","ThVC","ThVC.mat"),
               ("System Title","Combined Flight Control System (Roll, Pitch, Yaw)","fcs.m"),
               ("System Title","Combined Actuator TVC and Throttle Control Actuators","comb_actuator.m"),
               ("System Title","Open-Loop System","openloop.m"),("System Title","Closed-Loop Simulation","closedloop.m")]
    s = "CONVERT TO MATLAB FORMAT ......\nMatlab Export%s\n! the seed's Mat_Frequ / Mat_Sim files\n" % sfx
    for k,t,f in items:
        s += "%s : %s\nFile Name    : %s\n" % (k.ljust(12), t, f)
    return s + "-"*80 + "\n"
def batch(eo):
    sfx = ", Engine-9 Out" if eo else ""
    veh = "Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec"+sfx
    name = "ThVC_eo" if eo else "ThVC"
    lines = ["BATCH MODE INSTRUCTIONS ......",
             ("Engine-Out Multi-Engine Booster Models" if eo else "Multi-Engine Booster Models, Max-Q"),
             "! runs every dataset of this file in order (maxq-cli batch %s.Inp --overwrite)" % ("Eng-Out-RLB" if eo else "Multi-Eng-RLB"),
             "Flight Vehicle      : "+veh,
             "Mixing Logic        : %s Mixing Logic, Max-Q" % name]
    if not eo:
        lines += ["Actuator Model      : Actuator 2nd Order", "Actuator Model      : Throttle Actuators"]
    lines += ["Actuator Model      : Combined Actuator TVC and Throttle Control Actuators"]
    if not eo:
        lines += ["Transfer Functions  : Ascent Pitch FCS, High Q_bar", "Transfer Functions  : Lateral FCS for High Q_bar",
                  "System Connection   : Combined Flight Control System (Roll, Pitch, Yaw)"]
    lines += ["System Connection   : Open-Loop System"+sfx, "System Connection   : Closed-Loop Simulation"+sfx,
              "Frequency Analysis  : Stability Analysis"+sfx, "Convert to Matlab   : Matlab Export"+sfx]
    return "\n".join(lines)+"\n"+"-"*80+"\n"
import re
def fix_eo_loops(s):
    return s
nom = batch(False)+open('vehicle_nom.txt').read()+mixing(False)+actuators(False)+fcs()+inter(False)+open('loops_nom.txt').read()+analysis(False)+convert(False)
open(sys.argv[1]+"/Multi-Eng-RLB.Inp","w").write(nom)
def importfcs():
    return """IMPORT FROM MATLAB FORMAT ......
Flight Control System from the nominal project
! The FCS does not change after the failure: import the one designed in Multi-Eng-RLB.Inp
! (exported there as fcs.m; run Multi-Eng-RLB.Inp's batch first).
System Title : Combined Flight Control System (Roll, Pitch, Yaw)
M-File       : fcs.m
--------------------------------------------------------------------------------
"""
b = batch(True).split("\n")
b.insert(3, "Import from Matlab  : Flight Control System from the nominal project")
eo = "\n".join(b)+open('vehicle_eo.txt').read()+mixing(True)+actuators(True)+importfcs()+open('loops_eo.txt').read()+analysis(True)+convert(True)
open(sys.argv[1]+"/Eng-Out-RLB.Inp","w").write(eo)

import math
LIMITS = [(k, 10.0 if k <= 3 else 5.0) for k in range(1,10)]
def simmodel(eo):
    sfx = ", Engine-9 Out" if eo else ""
    veh = "Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec"+sfx
    mix = "ThVC_eo" if eo else "ThVC"
    outs = [("phi","rad"),("theta","rad"),("psi","rad"),("p","rad/sec"),("q","rad/sec"),("r","rad/sec"),("alpha","rad"),("beta","rad"),("Nz","ft/sec^2"),("Ny","ft/sec^2")] \
        + [("dp_%d"%k,"rad") for k in range(1,10)]+[("dy_%d"%k,"rad") for k in range(1,10)]+[("thr_%d"%k,"dT/T") for k in range(4,10)]
    cmds = ["dpc_%d"%k for k in range(1,10)]+["dyc_%d"%k for k in range(1,10)]+["thrc_%d"%k for k in range(4,10)]
    units = ["rad"]*18+["dT/T"]*6
    s = """INTERCONNECTION OF SYSTEMS ......
Closed-Loop Simulation Model%s
! The closed loop of the time simulations, with the 24 mixing-logic commands brought out as
! outputs (<name>_mix) and the actuator commands as inputs, so the simulator can put the gimbal
! deflection and throttle limits between them (a SIMULATION dataset closes <name> = sat(<name>_mix)).
Subsystem Vehicle : %s
Subsystem Act     : Combined Actuator TVC and Throttle Control Actuators
Subsystem FCS     : Combined Flight Control System (Roll, Pitch, Yaw)
Act.1-18 -> Vehicle.1-18, Gain : 1.0
Act.37-42 -> Vehicle.19-24, Gain : 1.0
Act.19-36 -> Vehicle.25-42, Gain : 1.0
Vehicle.11-28 -> Act.25-42, Gain : 1.0
Vehicle.phi -> FCS.phi_err, Gain : 1.0
Vehicle.theta -> FCS.theta_err, Gain : 1.0
Vehicle.psi -> FCS.psi_err, Gain : 1.0
Vehicle.p -> FCS.p, Gain : 1.0
Vehicle.q -> FCS.q, Gain : 1.0
Vehicle.r -> FCS.r, Gain : 1.0
Vehicle.Nz -> FCS.Nz, Gain : 1.0
Vehicle.Ny -> FCS.Ny, Gain : 1.0
Input 1 Name : phi_cmd (rad)
Input 2 Name : theta_cmd (rad)
Input 3 Name : psi_cmd (rad)
Input 4 Name : gust (ft/sec)
""" % (" (Engine-9 Out)" if eo else "", veh)
    for i,(c,u) in enumerate(zip(cmds,units)):
        s += "Input %d Name : %s (%s)\n" % (5+i, c, u)
    for i,(n,u) in enumerate(outs):
        s += "Output %d Name : %s (%s)\n" % (1+i, n, u)
    for i,(c,u) in enumerate(zip(cmds,units)):
        s += "Output %d Name : %s_mix (%s)\n" % (35+i, c, u)
    s += """Input 1 -> FCS.phi_err, Gain : -1.0
Input 2 -> FCS.theta_err, Gain : -1.0
Input 3 -> FCS.psi_err, Gain : -1.0
Input 4 -> Vehicle.gust, Gain : 1.0
Input 5-28 -> Act.1-24, Gain : 1.0
FCS.* -> Output 35-58 via %s, Gain : 1.0
Vehicle.4-6 -> Output 1-3, Gain : 1.0
Vehicle.1-3 -> Output 4-6, Gain : 1.0
Vehicle.7-10 -> Output 7-10, Gain : 1.0
Act.1-18 -> Output 11-28, Gain : 1.0
Act.37-42 -> Output 29-34, Gain : 1.0
-----------------------------------------------------------------------
""" % mix
    return s
def simulation(eo):
    d2r = math.pi/180
    L = []
    if eo:
        L += ["SIMULATION ......", "Engine 9 Failure at 8 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg",
              "! The seed's CL_Sim_Nom + CL_Sim_EOut runs as one simulation: the nominal closed loop for 8 s,",
              "! then the engine-out vehicle and mixing matrix ThVC_eo; every state is carried across by name.",
              "Phase (start time, system title)              : 0.0 , Closed-Loop Simulation Model",
              "Phase (start time, system title)              : 8.0 , Closed-Loop Simulation Model (Engine-9 Out)"]
    else:
        L += ["SIMULATION ......", "Nominal 40 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg",
              "! all 9 engines; attitude command and wind shear applied together",
              "Phase (start time, system title)              : 0.0 , Closed-Loop Simulation Model"]
    for k, lim in LIMITS:
        L.append("Limit (z output, v input, lower, upper, name) : dpc_%d_mix , dpc_%d , %.10g , %.10g , pitch gimbal %d" % (k,k,-lim*d2r,lim*d2r,k))
    for k, lim in LIMITS:
        ly = 10.0 if k <= 3 else 1.0
        L.append("Limit (z output, v input, lower, upper, name) : dyc_%d_mix , dyc_%d , %.10g , %.10g , yaw gimbal %d" % (k,k,-ly*d2r,ly*d2r,k))
    for k in range(4,10):
        L.append("Limit (z output, v input, lower, upper, name) : thrc_%d_mix , thrc_%d , -0.45 , 0.45 , throttle %d" % (k,k,k))
    L += ["Input Step (input, amplitude, time)           : phi_cmd , %.10g , 0.0" % (-2*d2r),
          "Input Step (input, amplitude, time)           : theta_cmd , %.10g , 0.0" % (2*d2r),
          "Input Step (input, amplitude, time)           : psi_cmd , %.10g , 0.0" % (2*d2r),
          "! 30 ft/s wind shear smoothed by a 1.5 s first-order low-pass filter",
          "Input Lag (input, amplitude, time, tau)       : gust , 30.0 , 0.0 , 1.5",
          "Duration (sec)                                : 40.0",
          "Output Interval (sec)                         : 0.005",
          "Output File                                   : %s" % ("sim_engine_out.csv" if eo else "sim_nominal.csv"),
          "-"*80]
    return "\n".join(L)+"\n"
def importsim():
    return """IMPORT FROM MATLAB FORMAT ......
Nominal Simulation Model from the nominal project
! the first phase of the engine-failure simulation (exported by Multi-Eng-RLB.Inp as closedloop_sim.m)
System Title : Closed-Loop Simulation Model
M-File       : closedloop_sim.m
--------------------------------------------------------------------------------
"""
nom = nom.replace("Convert to Matlab   : Matlab Export\n", "System Connection   : Closed-Loop Simulation Model\nConvert to Matlab   : Matlab Export\nSimulation          : Nominal 40 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg\n")
conv_old = convert(False)
conv_new = conv_old.replace("-"*80+"\n", "System Title : Closed-Loop Simulation Model\nFile Name    : closedloop_sim.m\n"+"-"*80+"\n")
nom = nom.replace(conv_old, "") + simmodel(False) + conv_new + simulation(False)
open(sys.argv[1]+"/Multi-Eng-RLB.Inp","w").write(nom)
eo = eo.replace("Convert to Matlab   : Matlab Export, Engine-9 Out\n", "Import from Matlab  : Nominal Simulation Model from the nominal project\nSystem Connection   : Closed-Loop Simulation Model (Engine-9 Out)\nConvert to Matlab   : Matlab Export, Engine-9 Out\nSimulation          : Engine 9 Failure at 8 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg\n")
eo = eo + importsim() + simmodel(True) + simulation(True)
open(sys.argv[1]+"/Eng-Out-RLB.Inp","w").write(eo)
