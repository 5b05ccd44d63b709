#!/usr/bin/env python3
"""Writes Multi-Eng-RLB-Flex.Mod: ILLUSTRATIVE bending modes of the Shuttle / external tank /
liquid fly-back booster stack at Max-Q (not finite-element results).

The stack is treated as a uniform free-free beam of length L = 190 ft along x (VRP at the tank
tip, x from 0 to -190 ft), with the free-free beam functions
    phi_n(xi) = cosh(b xi) + cos(b xi) - s (sinh(b xi) + sin(b xi)),  xi = -x / L,
scaled to 1 ft at the ends, generalized mass M = m / 4 (uniform beam, m = 133,650 slug).
Pitch bending moves nodes along z with slope sigma_y = -d phi_z / dx; yaw bending along y with
sigma_z = +d phi_y / dx (right-handed rotations, body axes x forward, z down). A booster-local
pitch mode moves the booster nodes (z > 20 ft) more than the orbiter / tank nodes, and a first
torsion mode rotates the sections about x (nodes off the axis translate by sigma_x x r).
Run: python3 make_modal_data.py > Multi-Eng-RLB-Flex.Mod
"""
import math

L = 190.0
MASS = 133650.0
BETA = {1: (4.730040745, 0.982502215), 2: (7.853204624, 1.000777312), 3: (10.99560784, 0.999966450)}

nodes = [
    (101, "Gimbal-SSME-1", -172.0, 0.0, -32.0), (102, "Gimbal-SSME-2", -174.0, -4.5, -27.0),
    (103, "Gimbal-SSME-3", -174.0, 4.5, -27.0), (104, "Gimbal-LRB-4L", -176.0, -24.0, 30.0),
    (105, "Gimbal-LRB-5L", -176.0, -16.0, 30.0), (106, "Gimbal-LRB-6L", -176.0, -8.0, 30.0),
    (107, "Gimbal-LRB-7R", -176.0, 8.0, 30.0), (108, "Gimbal-LRB-8R", -176.0, 24.0, 30.0),
    (109, "Gimbal-LRB-9R", -176.0, 16.0, 30.0),
    (201, "Tank-ET-LO2", -35.0, 0.0, 0.0), (202, "Tank-ET-LH2", -115.0, 0.0, 0.0),
    (203, "Tank-LRB-LOX-L", -70.0, -8.0, 28.0), (204, "Tank-LRB-LOX-R", -70.0, 8.0, 28.0),
    (205, "Tank-LRB-RP1-L", -130.0, -8.0, 28.0), (206, "Tank-LRB-RP1-R", -130.0, 8.0, 28.0),
    (301, "Gyro", -60.0, 0.0, 0.0), (302, "Accelerometer", -80.0, 0.0, 0.0),
    (401, "Nose", 0.0, 0.0, 0.0), (402, "Tail", -190.0, 0.0, 0.0),
]

def beam(n, x):
    b, s = BETA[n]
    xi = -x / L
    phi = math.cosh(b * xi) + math.cos(b * xi) - s * (math.sinh(b * xi) + math.sin(b * xi))
    dphi = b * (math.sinh(b * xi) - math.sin(b * xi) - s * (math.cosh(b * xi) + math.cos(b * xi)))
    return 0.5 * phi, -0.5 * dphi / L   # phi (ft), d phi / dx (per ft)

# number, name, freq (Hz), zeta, generalized mass, shape function
def pitch(n, booster_gain=1.0, other_gain=1.0):
    def f(x, y, z):
        p, dp = beam(n, x)
        g = booster_gain if z > 20.0 else other_gain
        return (0.0, 0.0, g * p), (0.0, -g * dp, 0.0)
    return f

def yaw(n):
    def f(x, y, z):
        p, dp = beam(n, x)
        return (0.0, p, 0.0), (0.0, 0.0, dp)
    return f

def torsion(x, y, z):
    sx = math.cos(math.pi * (-x / L))   # free-free torsion, 1 rad at the nose
    r = (0.0, y, z - 2.0)               # elastic axis through the CG height
    return (0.0, -sx * r[2], sx * r[1]), (sx, 0.0, 0.0)

modes = [
    (1, "1st pitch bending", 2.30, 0.008, MASS / 4, pitch(1)),
    (2, "1st yaw bending", 2.60, 0.008, MASS / 4, yaw(1)),
    (3, "2nd pitch bending", 5.60, 0.007, MASS / 4, pitch(2)),
    (4, "2nd yaw bending", 6.20, 0.007, MASS / 4, yaw(2)),
    (5, "booster pitch (local)", 8.40, 0.010, MASS / 6, pitch(2, 1.0, 0.3)),
    (6, "3rd pitch bending", 10.5, 0.010, MASS / 4, pitch(3)),
    (7, "3rd yaw bending", 11.3, 0.010, MASS / 4, yaw(3)),
    (8, "1st torsion", 12.8, 0.010, 6.5e7 / 2, torsion),
]

print("MODAL DATA ......")
print("Illustrative bending modes of the Shuttle / ET / liquid fly-back booster stack at Max-Q")
print("! ILLUSTRATIVE values (not finite-element results), written by make_modal_data.py:")
print("! uniform free-free beam, L = 190 ft, shapes 1 ft at the ends, M = m/4; see README.md")
for m in modes:
    print(f"! mode {m[0]}: {m[1]}")
print("Frequency Unit (Hz or rad/s)                        : Hz")
print(f"Number of Modes                                     : {len(modes)}")
print(f"Number of Nodes                                     : {len(nodes)}")
for m in modes:
    print(f"Mode  Number, Frequency, Damping, Generalized Mass  : {m[0]}  {m[2]:.4f}  {m[3]:.4f}  {m[4]:.1f}")
for n in nodes:
    print(f"Node  Id, Name, X Y Z (ft)                          : {n[0]}  {n[1]}  {n[2]:.2f}  {n[3]:.2f}  {n[4]:.2f}")
for m in modes:
    for n in nodes:
        p, s = m[5](n[2], n[3], n[4])
        print("Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : %d %d  %.6e %.6e %.6e  %.6e %.6e %.6e"
              % ((m[0], n[0]) + tuple(p) + tuple(s)))
print("-" * 80)
