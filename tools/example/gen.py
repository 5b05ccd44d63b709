import sys, importlib
sys.path.insert(0,'.')
P = importlib.import_module('fcs_params').P
def ro(w,z): return "  Numerator   : %.6g\n  Denominator : 1.0  %.6g  %.6g\n"%(w*w, 2*z*w, w*w)
def fcs():
    L=[]
    L.append("""SYSTEM OF TRANSFER FUNCTIONS ......
Ascent Pitch FCS, High Q_bar
! Pitch FCS at high dynamic pressure. theta_err = theta - theta_cmd.
!   u_q = -G MRO(s) [ 0.24 theta_err + 0.00696/s theta_err + q - Kw MQHP(s) q + Knz MNZ_LAG(s) Nz ]
! MQHP = a/(s+a): subtracting it from q leaves the high-passed rate q s/(s+a) (Kw = 1), so the
! attitude loop is not slowed by rate feedback at low frequency. MNZ_LAG filters the Nz load
! relief (Knz < 0: nose down when Nz < 0, i.e. when alpha > 0). MRO: second-order roll-off.
Continuous""")
    L.append("TF 1 : MQHP\n  Numerator   : %.6g\n  Denominator : 1.0  %.6g"%(P['pitch_a'],P['pitch_a']))
    L.append("TF 2 : MNZ_LAG\n  Numerator   : 1.0\n  Denominator : %.6g  1.0"%P['nz_tau'])
    L.append("TF 3 : MRO\n"+ro(P['pitch_ro_w'],P['pitch_ro_z']).rstrip())
    L.append("TF 4 : Integrator\n  Numerator   : 1.0\n  Denominator : 1.0  0.0")
    L.append("""Input 2 {Pitch Rate} -> TF 1 {MQHP}, Gain : 1.0
Input 2 {Pitch Rate} -> TF 3 {MRO}, Gain : 1.0
Input 1 {Theta Error} -> TF 3 {MRO}, Gain : 0.24
Input 1 {Theta Error} -> TF 4 {Integrator}, Gain : 0.00696
Input 3 {Normal Acceleration} -> TF 2 {MNZ_LAG}, Gain : 1.0
TF 1 {MQHP} -> TF 3 {MRO}, Gain : %.6g
TF 2 {MNZ_LAG} -> TF 3 {MRO}, Gain : %.6g
TF 4 {Integrator} -> TF 3 {MRO}, Gain : 1.0
TF 3 {MRO} -> Output 1 {Pitch Accel Demand}, Gain : %.6g
Input 1 Name : theta_err (rad)
Input 2 Name : q (rad/sec)
Input 3 Name : Nz (ft/sec^2)
Output 1 Name : qdot_cmd (rad/sec^2)
-----------------------------------------------------------------------"""%(-P['pitch_Kw'],P['pitch_Knz'],-P['pitch_G']))
    L.append("""SYSTEM OF TRANSFER FUNCTIONS ......
Lateral FCS for High Q_bar
! Roll and yaw FCS at high dynamic pressure, with Ny load relief. Errors are attitude - command.
!   u_p = -Gp RRO(s) [ Kphi phi_err + p ]
!   u_r = -Gr YRO(s) [ 0.24 psi_err + 0.00696/s psi_err + r - Kw YQHP(s) r + Kny NY_LAG(s) Ny ]
! Kny > 0: yaw toward the wind when Ny < 0 (beta > 0), which reduces beta.
Continuous""")
    L.append("TF 1 : RRO\n"+ro(P['roll_ro_w'],P['roll_ro_z']).rstrip())
    L.append("TF 2 : YQHP\n  Numerator   : %.6g\n  Denominator : 1.0  %.6g"%(P['yaw_a'],P['yaw_a']))
    L.append("TF 3 : NY_LAG\n  Numerator   : 1.0\n  Denominator : %.6g  1.0"%P['ny_tau'])
    L.append("TF 4 : YRO\n"+ro(P['yaw_ro_w'],P['yaw_ro_z']).rstrip())
    L.append("TF 5 : YInteg\n  Numerator   : 1.0\n  Denominator : 1.0  0.0")
    L.append("""Input 1 {Roll Error} -> TF 1 {RRO}, Gain : %.6g
Input 2 {Roll Rate} -> TF 1 {RRO}, Gain : 1.0
Input 3 {Yaw Error} -> TF 4 {YRO}, Gain : 0.24
Input 3 {Yaw Error} -> TF 5 {YInteg}, Gain : 0.00696
Input 4 {Yaw Rate} -> TF 4 {YRO}, Gain : 1.0
Input 4 {Yaw Rate} -> TF 2 {YQHP}, Gain : 1.0
Input 5 {Lateral Acceleration} -> TF 3 {NY_LAG}, Gain : 1.0
TF 2 {YQHP} -> TF 4 {YRO}, Gain : %.6g
TF 3 {NY_LAG} -> TF 4 {YRO}, Gain : %.6g
TF 5 {YInteg} -> TF 4 {YRO}, Gain : 1.0
TF 1 {RRO} -> Output 1 {Roll Accel Demand}, Gain : %.6g
TF 4 {YRO} -> Output 2 {Yaw Accel Demand}, Gain : %.6g
Input 1 Name : phi_err (rad)
Input 2 Name : p (rad/sec)
Input 3 Name : psi_err (rad)
Input 4 Name : r (rad/sec)
Input 5 Name : Ny (ft/sec^2)
Output 1 Name : pdot_cmd (rad/sec^2)
Output 2 Name : rdot_cmd (rad/sec^2)
-----------------------------------------------------------------------"""%(P['roll_Kphi'],-P['yaw_Kw'],P['yaw_Kny'],-P['roll_G'],-P['yaw_G']))
    return "\n".join(L)+"\n"
def inter(eo):
    sfx = ", Engine-9 Out" if eo else ""
    veh = "Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec"+sfx
    mix = "ThVC_eo" if eo else "ThVC"
    return """INTERCONNECTION OF SYSTEMS ......
Combined Flight Control System (Roll, Pitch, Yaw)
! pitch and lateral FCS side by side: inputs attitude errors, rates, accelerometers
Subsystem Pitch   : Ascent Pitch FCS, High Q_bar
Subsystem Lateral : Lateral FCS for High Q_bar
Input 1 Name : phi_err (rad)
Input 2 Name : theta_err (rad)
Input 3 Name : psi_err (rad)
Input 4 Name : p (rad/sec)
Input 5 Name : q (rad/sec)
Input 6 Name : r (rad/sec)
Input 7 Name : Nz (ft/sec^2)
Input 8 Name : Ny (ft/sec^2)
Output 1 Name : DP_tvc (rad/sec^2)
Output 2 Name : DQ_tvc (rad/sec^2)
Output 3 Name : DR_tvc (rad/sec^2)
Input 1 -> Lateral.phi_err, Gain : 1.0
Input 2 -> Pitch.theta_err, Gain : 1.0
Input 3 -> Lateral.psi_err, Gain : 1.0
Input 4 -> Lateral.p, Gain : 1.0
Input 5 -> Pitch.q, Gain : 1.0
Input 6 -> Lateral.r, Gain : 1.0
Input 7 -> Pitch.Nz, Gain : 1.0
Input 8 -> Lateral.Ny, Gain : 1.0
Lateral.pdot_cmd -> Output 1, Gain : 1.0
Pitch.qdot_cmd -> Output 2, Gain : 1.0
Lateral.rdot_cmd -> Output 3, Gain : 1.0
-----------------------------------------------------------------------
""" if not eo else ""
def loops(eo):
    sfx = ", Engine-9 Out" if eo else ""
    veh = "Throttable Multi-Engine Launch Vehicle at Max-Q, T=72 sec"+sfx
    mix = "ThVC_eo" if eo else "ThVC"
    ol = "Open-Loop System"+sfx
    cl = "Closed-Loop Simulation"+sfx
    common = """Subsystem Vehicle : %s
Subsystem Act     : Combined Actuator TVC and Throttle Control Actuators
Subsystem FCS     : Combined Flight Control System (Roll, Pitch, Yaw)
! actuator deflections, gimbal accelerations and throttles drive the vehicle
Act.1-18 -> Vehicle.1-18, Gain : 1.0
Act.37-42 -> Vehicle.19-24, Gain : 1.0
Act.19-36 -> Vehicle.25-42, Gain : 1.0
! load-torque feedback from the vehicle to the gimbal actuators
Vehicle.11-28 -> Act.25-42, Gain : 1.0
! attitude errors (attitude - command), rates and accelerometers to the FCS
Vehicle.phi -> FCS.phi_err, Gain : 1.0
Vehicle.theta -> FCS.theta_err, Gain : 1.0
Vehicle.psi -> FCS.psi_err, Gain : 1.0
Vehicle.p -> FCS.p, Gain : 1.0
Vehicle.q -> FCS.q, Gain : 1.0
Vehicle.r -> FCS.r, Gain : 1.0
Vehicle.Nz -> FCS.Nz, Gain : 1.0
Vehicle.Ny -> FCS.Ny, Gain : 1.0
"""%veh
    return """INTERCONNECTION OF SYSTEMS ......
%s
! Loop broken at the FCS / mixing-logic interface: inputs 1-3 are the roll, pitch, yaw demands
! entering the mixing matrix, outputs 1-3 the FCS demands. The loop closes with Input k = Output k.
%s""" % (ol, common) + """Input 1 Name : DP_mix (rad/sec^2)
Input 2 Name : DQ_mix (rad/sec^2)
Input 3 Name : DR_mix (rad/sec^2)
Input 4 Name : gust (ft/sec)
Output 1 Name : DP_tvc (rad/sec^2)
Output 2 Name : DQ_tvc (rad/sec^2)
Output 3 Name : DR_tvc (rad/sec^2)
Input 1-3 -> Act.1-24 via %s, Gain : 1.0
Input 4 -> Vehicle.gust, Gain : 1.0
FCS.* -> Output 1-3, Gain : 1.0
-----------------------------------------------------------------------
INTERCONNECTION OF SYSTEMS ......
%s
! All loops closed: attitude commands and the wind gust in; attitudes, rates, incidences,
! accelerometers, every gimbal deflection and throttle out.
%s""" % (mix, cl, common) + """FCS.* -> Act.1-24 via %s, Gain : 1.0
Input 1 Name : phi_cmd (rad)
Input 2 Name : theta_cmd (rad)
Input 3 Name : psi_cmd (rad)
Input 4 Name : gust (ft/sec)
Input 1 -> FCS.phi_err, Gain : -1.0
Input 2 -> FCS.theta_err, Gain : -1.0
Input 3 -> FCS.psi_err, Gain : -1.0
Input 4 -> Vehicle.gust, Gain : 1.0
""" % mix + "\n".join("Output %d Name : %s (%s)"%(i+1,n,u) for i,(n,u) in enumerate(
   [("phi","rad"),("theta","rad"),("psi","rad"),("p","rad/sec"),("q","rad/sec"),("r","rad/sec"),("alpha","rad"),("beta","rad"),("Nz","ft/sec^2"),("Ny","ft/sec^2")]
   +[("dp_%d"%k,"rad") for k in range(1,10)]+[("dy_%d"%k,"rad") for k in range(1,10)]+[("thr_%d"%k,"dT/T") for k in range(4,10)])) + """
Vehicle.4-6 -> Output 1-3, Gain : 1.0
Vehicle.1-3 -> Output 4-6, Gain : 1.0
Vehicle.7-10 -> Output 7-10, Gain : 1.0
Act.1-18 -> Output 11-28, Gain : 1.0
Act.37-42 -> Output 29-34, Gain : 1.0
-----------------------------------------------------------------------
"""
open("fcs.txt","w").write(fcs()+inter(False))
open("loops_nom.txt","w").write(loops(False))
open("loops_eo.txt","w").write(loops(True))
