MODAL DATA ......
Illustrative bending modes of the Shuttle / ET / liquid fly-back booster stack at Max-Q
! ILLUSTRATIVE values (not finite-element results), written by make_modal_data.py:
! uniform free-free beam, L = 190 ft, shapes 1 ft at the ends, M = m/4; see README.md
! mode 1: 1st pitch bending
! mode 2: 1st yaw bending
! mode 3: 2nd pitch bending
! mode 4: 2nd yaw bending
! mode 5: booster pitch (local)
! mode 6: 3rd pitch bending
! mode 7: 3rd yaw bending
! mode 8: 1st torsion
Frequency Unit (Hz or rad/s)                        : Hz
Number of Modes                                     : 8
Number of Nodes                                     : 19
Mode  Number, Frequency, Damping, Generalized Mass  : 1  2.3000  0.0080  33412.5
Mode  Number, Frequency, Damping, Generalized Mass  : 2  2.6000  0.0080  33412.5
Mode  Number, Frequency, Damping, Generalized Mass  : 3  5.6000  0.0070  33412.5
Mode  Number, Frequency, Damping, Generalized Mass  : 4  6.2000  0.0070  33412.5
Mode  Number, Frequency, Damping, Generalized Mass  : 5  8.4000  0.0100  22275.0
Mode  Number, Frequency, Damping, Generalized Mass  : 6  10.5000  0.0100  33412.5
Mode  Number, Frequency, Damping, Generalized Mass  : 7  11.3000  0.0100  33412.5
Mode  Number, Frequency, Damping, Generalized Mass  : 8  12.8000  0.0100  32500000.0
Node  Id, Name, X Y Z (ft)                          : 101  Gimbal-SSME-1  -172.00  0.00  -32.00
Node  Id, Name, X Y Z (ft)                          : 102  Gimbal-SSME-2  -174.00  -4.50  -27.00
Node  Id, Name, X Y Z (ft)                          : 103  Gimbal-SSME-3  -174.00  4.50  -27.00
Node  Id, Name, X Y Z (ft)                          : 104  Gimbal-LRB-4L  -176.00  -24.00  30.00
Node  Id, Name, X Y Z (ft)                          : 105  Gimbal-LRB-5L  -176.00  -16.00  30.00
Node  Id, Name, X Y Z (ft)                          : 106  Gimbal-LRB-6L  -176.00  -8.00  30.00
Node  Id, Name, X Y Z (ft)                          : 107  Gimbal-LRB-7R  -176.00  8.00  30.00
Node  Id, Name, X Y Z (ft)                          : 108  Gimbal-LRB-8R  -176.00  24.00  30.00
Node  Id, Name, X Y Z (ft)                          : 109  Gimbal-LRB-9R  -176.00  16.00  30.00
Node  Id, Name, X Y Z (ft)                          : 201  Tank-ET-LO2  -35.00  0.00  0.00
Node  Id, Name, X Y Z (ft)                          : 202  Tank-ET-LH2  -115.00  0.00  0.00
Node  Id, Name, X Y Z (ft)                          : 203  Tank-LRB-LOX-L  -70.00  -8.00  28.00
Node  Id, Name, X Y Z (ft)                          : 204  Tank-LRB-LOX-R  -70.00  8.00  28.00
Node  Id, Name, X Y Z (ft)                          : 205  Tank-LRB-RP1-L  -130.00  -8.00  28.00
Node  Id, Name, X Y Z (ft)                          : 206  Tank-LRB-RP1-R  -130.00  8.00  28.00
Node  Id, Name, X Y Z (ft)                          : 301  Gyro  -60.00  0.00  0.00
Node  Id, Name, X Y Z (ft)                          : 302  Accelerometer  -80.00  0.00  0.00
Node  Id, Name, X Y Z (ft)                          : 401  Nose  0.00  0.00  0.00
Node  Id, Name, X Y Z (ft)                          : 402  Tail  -190.00  0.00  0.00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 101  0.000000e+00 0.000000e+00 5.612639e-01  0.000000e+00 2.412707e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 102  0.000000e+00 0.000000e+00 6.096172e-01  0.000000e+00 2.422278e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 103  0.000000e+00 0.000000e+00 6.096172e-01  0.000000e+00 2.422278e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 104  0.000000e+00 0.000000e+00 6.581419e-01  0.000000e+00 2.429872e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 105  0.000000e+00 0.000000e+00 6.581419e-01  0.000000e+00 2.429872e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 106  0.000000e+00 0.000000e+00 6.581419e-01  0.000000e+00 2.429872e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 107  0.000000e+00 0.000000e+00 6.581419e-01  0.000000e+00 2.429872e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 108  0.000000e+00 0.000000e+00 6.581419e-01  0.000000e+00 2.429872e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 109  0.000000e+00 0.000000e+00 6.581419e-01  0.000000e+00 2.429872e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 201  0.000000e+00 0.000000e+00 1.638347e-01  0.000000e+00 -2.230037e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 202  0.000000e+00 0.000000e+00 -5.109352e-01  0.000000e+00 9.536404e-03 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 203  0.000000e+00 0.000000e+00 -4.577666e-01  0.000000e+00 -1.171064e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 204  0.000000e+00 0.000000e+00 -4.577666e-01  0.000000e+00 -1.171064e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 205  0.000000e+00 0.000000e+00 -3.205103e-01  0.000000e+00 1.563798e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 206  0.000000e+00 0.000000e+00 -3.205103e-01  0.000000e+00 1.563798e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 301  0.000000e+00 0.000000e+00 -3.205103e-01  0.000000e+00 -1.563798e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 302  0.000000e+00 0.000000e+00 -5.529467e-01  0.000000e+00 -7.251874e-03 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 401  0.000000e+00 0.000000e+00 1.000000e+00  0.000000e+00 -2.445934e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 1 402  0.000000e+00 0.000000e+00 1.000000e+00  0.000000e+00 2.445934e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 101  0.000000e+00 5.612639e-01 0.000000e+00  0.000000e+00 0.000000e+00 -2.412707e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 102  0.000000e+00 6.096172e-01 0.000000e+00  0.000000e+00 0.000000e+00 -2.422278e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 103  0.000000e+00 6.096172e-01 0.000000e+00  0.000000e+00 0.000000e+00 -2.422278e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 104  0.000000e+00 6.581419e-01 0.000000e+00  0.000000e+00 0.000000e+00 -2.429872e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 105  0.000000e+00 6.581419e-01 0.000000e+00  0.000000e+00 0.000000e+00 -2.429872e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 106  0.000000e+00 6.581419e-01 0.000000e+00  0.000000e+00 0.000000e+00 -2.429872e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 107  0.000000e+00 6.581419e-01 0.000000e+00  0.000000e+00 0.000000e+00 -2.429872e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 108  0.000000e+00 6.581419e-01 0.000000e+00  0.000000e+00 0.000000e+00 -2.429872e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 109  0.000000e+00 6.581419e-01 0.000000e+00  0.000000e+00 0.000000e+00 -2.429872e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 201  0.000000e+00 1.638347e-01 0.000000e+00  0.000000e+00 0.000000e+00 2.230037e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 202  0.000000e+00 -5.109352e-01 0.000000e+00  0.000000e+00 0.000000e+00 -9.536404e-03
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 203  0.000000e+00 -4.577666e-01 0.000000e+00  0.000000e+00 0.000000e+00 1.171064e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 204  0.000000e+00 -4.577666e-01 0.000000e+00  0.000000e+00 0.000000e+00 1.171064e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 205  0.000000e+00 -3.205103e-01 0.000000e+00  0.000000e+00 0.000000e+00 -1.563798e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 206  0.000000e+00 -3.205103e-01 0.000000e+00  0.000000e+00 0.000000e+00 -1.563798e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 301  0.000000e+00 -3.205103e-01 0.000000e+00  0.000000e+00 0.000000e+00 1.563798e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 302  0.000000e+00 -5.529467e-01 0.000000e+00  0.000000e+00 0.000000e+00 7.251874e-03
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 401  0.000000e+00 1.000000e+00 0.000000e+00  0.000000e+00 0.000000e+00 2.445934e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 2 402  0.000000e+00 1.000000e+00 0.000000e+00  0.000000e+00 0.000000e+00 -2.445934e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 101  0.000000e+00 0.000000e+00 -2.663010e-01  0.000000e+00 -3.905504e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 102  0.000000e+00 0.000000e+00 -3.450791e-01  0.000000e+00 -3.970161e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 103  0.000000e+00 0.000000e+00 -3.450791e-01  0.000000e+00 -3.970161e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 104  0.000000e+00 0.000000e+00 -4.250240e-01  0.000000e+00 -4.022309e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 105  0.000000e+00 0.000000e+00 -4.250240e-01  0.000000e+00 -4.022309e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 106  0.000000e+00 0.000000e+00 -4.250240e-01  0.000000e+00 -4.022309e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 107  0.000000e+00 0.000000e+00 -4.250240e-01  0.000000e+00 -4.022309e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 108  0.000000e+00 0.000000e+00 -4.250240e-01  0.000000e+00 -4.022309e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 109  0.000000e+00 0.000000e+00 -4.250240e-01  0.000000e+00 -4.022309e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 201  0.000000e+00 0.000000e+00 -3.177202e-01  0.000000e+00 -2.796848e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 202  0.000000e+00 0.000000e+00 5.021774e-01  0.000000e+00 1.869439e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 203  0.000000e+00 0.000000e+00 -5.834424e-01  0.000000e+00 1.367881e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 204  0.000000e+00 0.000000e+00 -5.834424e-01  0.000000e+00 1.367881e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 205  0.000000e+00 0.000000e+00 6.623677e-01  0.000000e+00 1.793356e-03 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 206  0.000000e+00 0.000000e+00 6.623677e-01  0.000000e+00 1.793356e-03 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 301  0.000000e+00 0.000000e+00 -6.623677e-01  0.000000e+00 1.793356e-03 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 302  0.000000e+00 0.000000e+00 -3.979843e-01  0.000000e+00 2.281959e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 401  0.000000e+00 0.000000e+00 1.000000e+00  0.000000e+00 -4.136478e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 3 402  0.000000e+00 0.000000e+00 -1.000000e+00  0.000000e+00 -4.136479e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 101  0.000000e+00 -2.663010e-01 0.000000e+00  0.000000e+00 0.000000e+00 3.905504e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 102  0.000000e+00 -3.450791e-01 0.000000e+00  0.000000e+00 0.000000e+00 3.970161e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 103  0.000000e+00 -3.450791e-01 0.000000e+00  0.000000e+00 0.000000e+00 3.970161e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 104  0.000000e+00 -4.250240e-01 0.000000e+00  0.000000e+00 0.000000e+00 4.022309e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 105  0.000000e+00 -4.250240e-01 0.000000e+00  0.000000e+00 0.000000e+00 4.022309e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 106  0.000000e+00 -4.250240e-01 0.000000e+00  0.000000e+00 0.000000e+00 4.022309e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 107  0.000000e+00 -4.250240e-01 0.000000e+00  0.000000e+00 0.000000e+00 4.022309e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 108  0.000000e+00 -4.250240e-01 0.000000e+00  0.000000e+00 0.000000e+00 4.022309e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 109  0.000000e+00 -4.250240e-01 0.000000e+00  0.000000e+00 0.000000e+00 4.022309e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 201  0.000000e+00 -3.177202e-01 0.000000e+00  0.000000e+00 0.000000e+00 2.796848e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 202  0.000000e+00 5.021774e-01 0.000000e+00  0.000000e+00 0.000000e+00 -1.869439e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 203  0.000000e+00 -5.834424e-01 0.000000e+00  0.000000e+00 0.000000e+00 -1.367881e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 204  0.000000e+00 -5.834424e-01 0.000000e+00  0.000000e+00 0.000000e+00 -1.367881e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 205  0.000000e+00 6.623677e-01 0.000000e+00  0.000000e+00 0.000000e+00 -1.793356e-03
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 206  0.000000e+00 6.623677e-01 0.000000e+00  0.000000e+00 0.000000e+00 -1.793356e-03
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 301  0.000000e+00 -6.623677e-01 0.000000e+00  0.000000e+00 0.000000e+00 -1.793356e-03
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 302  0.000000e+00 -3.979843e-01 0.000000e+00  0.000000e+00 0.000000e+00 -2.281959e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 401  0.000000e+00 1.000000e+00 0.000000e+00  0.000000e+00 0.000000e+00 4.136478e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 4 402  0.000000e+00 -1.000000e+00 0.000000e+00  0.000000e+00 0.000000e+00 4.136479e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 101  0.000000e+00 0.000000e+00 -7.989029e-02  0.000000e+00 -1.171651e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 102  0.000000e+00 0.000000e+00 -1.035237e-01  0.000000e+00 -1.191048e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 103  0.000000e+00 0.000000e+00 -1.035237e-01  0.000000e+00 -1.191048e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 104  0.000000e+00 0.000000e+00 -4.250240e-01  0.000000e+00 -4.022309e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 105  0.000000e+00 0.000000e+00 -4.250240e-01  0.000000e+00 -4.022309e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 106  0.000000e+00 0.000000e+00 -4.250240e-01  0.000000e+00 -4.022309e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 107  0.000000e+00 0.000000e+00 -4.250240e-01  0.000000e+00 -4.022309e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 108  0.000000e+00 0.000000e+00 -4.250240e-01  0.000000e+00 -4.022309e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 109  0.000000e+00 0.000000e+00 -4.250240e-01  0.000000e+00 -4.022309e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 201  0.000000e+00 0.000000e+00 -9.531605e-02  0.000000e+00 -8.390544e-03 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 202  0.000000e+00 0.000000e+00 1.506532e-01  0.000000e+00 5.608318e-03 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 203  0.000000e+00 0.000000e+00 -5.834424e-01  0.000000e+00 1.367881e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 204  0.000000e+00 0.000000e+00 -5.834424e-01  0.000000e+00 1.367881e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 205  0.000000e+00 0.000000e+00 6.623677e-01  0.000000e+00 1.793356e-03 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 206  0.000000e+00 0.000000e+00 6.623677e-01  0.000000e+00 1.793356e-03 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 301  0.000000e+00 0.000000e+00 -1.987103e-01  0.000000e+00 5.380068e-04 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 302  0.000000e+00 0.000000e+00 -1.193953e-01  0.000000e+00 6.845878e-03 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 401  0.000000e+00 0.000000e+00 3.000000e-01  0.000000e+00 -1.240944e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 5 402  0.000000e+00 0.000000e+00 -3.000000e-01  0.000000e+00 -1.240944e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 101  0.000000e+00 0.000000e+00 -2.782622e-03  0.000000e+00 4.979303e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 102  0.000000e+00 0.000000e+00 9.905485e-02  0.000000e+00 5.197906e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 103  0.000000e+00 0.000000e+00 9.905485e-02  0.000000e+00 5.197906e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 104  0.000000e+00 0.000000e+00 2.048744e-01  0.000000e+00 5.377662e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 105  0.000000e+00 0.000000e+00 2.048744e-01  0.000000e+00 5.377662e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 106  0.000000e+00 0.000000e+00 2.048744e-01  0.000000e+00 5.377662e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 107  0.000000e+00 0.000000e+00 2.048744e-01  0.000000e+00 5.377662e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 108  0.000000e+00 0.000000e+00 2.048744e-01  0.000000e+00 5.377662e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 109  0.000000e+00 0.000000e+00 2.048744e-01  0.000000e+00 5.377662e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 201  0.000000e+00 0.000000e+00 -6.027542e-01  0.000000e+00 -1.710102e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 202  0.000000e+00 0.000000e+00 2.911939e-01  0.000000e+00 -3.713434e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 203  0.000000e+00 0.000000e+00 9.664346e-02  0.000000e+00 4.013078e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 204  0.000000e+00 0.000000e+00 9.664346e-02  0.000000e+00 4.013078e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 205  0.000000e+00 0.000000e+00 -2.947648e-01  0.000000e+00 -3.588002e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 206  0.000000e+00 0.000000e+00 -2.947648e-01  0.000000e+00 -3.588002e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 301  0.000000e+00 0.000000e+00 -2.947649e-01  0.000000e+00 3.588002e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 302  0.000000e+00 0.000000e+00 4.627317e-01  0.000000e+00 3.099344e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 401  0.000000e+00 0.000000e+00 1.000000e+00  0.000000e+00 -5.786968e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 6 402  0.000000e+00 0.000000e+00 1.000002e+00  0.000000e+00 5.786979e-02 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 101  0.000000e+00 -2.782622e-03 0.000000e+00  0.000000e+00 0.000000e+00 -4.979303e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 102  0.000000e+00 9.905485e-02 0.000000e+00  0.000000e+00 0.000000e+00 -5.197906e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 103  0.000000e+00 9.905485e-02 0.000000e+00  0.000000e+00 0.000000e+00 -5.197906e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 104  0.000000e+00 2.048744e-01 0.000000e+00  0.000000e+00 0.000000e+00 -5.377662e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 105  0.000000e+00 2.048744e-01 0.000000e+00  0.000000e+00 0.000000e+00 -5.377662e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 106  0.000000e+00 2.048744e-01 0.000000e+00  0.000000e+00 0.000000e+00 -5.377662e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 107  0.000000e+00 2.048744e-01 0.000000e+00  0.000000e+00 0.000000e+00 -5.377662e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 108  0.000000e+00 2.048744e-01 0.000000e+00  0.000000e+00 0.000000e+00 -5.377662e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 109  0.000000e+00 2.048744e-01 0.000000e+00  0.000000e+00 0.000000e+00 -5.377662e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 201  0.000000e+00 -6.027542e-01 0.000000e+00  0.000000e+00 0.000000e+00 1.710102e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 202  0.000000e+00 2.911939e-01 0.000000e+00  0.000000e+00 0.000000e+00 3.713434e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 203  0.000000e+00 9.664346e-02 0.000000e+00  0.000000e+00 0.000000e+00 -4.013078e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 204  0.000000e+00 9.664346e-02 0.000000e+00  0.000000e+00 0.000000e+00 -4.013078e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 205  0.000000e+00 -2.947648e-01 0.000000e+00  0.000000e+00 0.000000e+00 3.588002e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 206  0.000000e+00 -2.947648e-01 0.000000e+00  0.000000e+00 0.000000e+00 3.588002e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 301  0.000000e+00 -2.947649e-01 0.000000e+00  0.000000e+00 0.000000e+00 -3.588002e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 302  0.000000e+00 4.627317e-01 0.000000e+00  0.000000e+00 0.000000e+00 -3.099344e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 401  0.000000e+00 1.000000e+00 0.000000e+00  0.000000e+00 0.000000e+00 5.786968e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 7 402  0.000000e+00 1.000002e+00 0.000000e+00  0.000000e+00 0.000000e+00 -5.786979e-02
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 101  0.000000e+00 -3.250522e+01 -0.000000e+00  -9.560358e-01 0.000000e+00 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 102  0.000000e+00 -2.799106e+01 4.343440e+00  -9.652089e-01 0.000000e+00 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 103  0.000000e+00 -2.799106e+01 -4.343440e+00  -9.652089e-01 0.000000e+00 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 104  0.000000e+00 2.725314e+01 2.335984e+01  -9.733266e-01 0.000000e+00 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 105  0.000000e+00 2.725314e+01 1.557323e+01  -9.733266e-01 0.000000e+00 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 106  0.000000e+00 2.725314e+01 7.786613e+00  -9.733266e-01 0.000000e+00 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 107  0.000000e+00 2.725314e+01 -7.786613e+00  -9.733266e-01 0.000000e+00 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 108  0.000000e+00 2.725314e+01 -2.335984e+01  -9.733266e-01 0.000000e+00 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 109  0.000000e+00 2.725314e+01 -1.557323e+01  -9.733266e-01 0.000000e+00 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 201  0.000000e+00 1.674333e+00 0.000000e+00  8.371665e-01 0.000000e+00 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 202  0.000000e+00 -6.493989e-01 -0.000000e+00  -3.246995e-01 0.000000e+00 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 203  0.000000e+00 -1.044408e+01 -3.213563e+00  4.016954e-01 0.000000e+00 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 204  0.000000e+00 -1.044408e+01 3.213563e+00  4.016954e-01 0.000000e+00 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 205  0.000000e+00 1.422065e+01 4.375585e+00  -5.469482e-01 0.000000e+00 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 206  0.000000e+00 1.422065e+01 -4.375585e+00  -5.469482e-01 0.000000e+00 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 301  0.000000e+00 1.093896e+00 0.000000e+00  5.469482e-01 0.000000e+00 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 302  0.000000e+00 4.909710e-01 0.000000e+00  2.454855e-01 0.000000e+00 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 401  0.000000e+00 2.000000e+00 0.000000e+00  1.000000e+00 0.000000e+00 0.000000e+00
Shape Mode, Node, phi xyz (ft), sigma xyz (rad)     : 8 402  0.000000e+00 -2.000000e+00 -0.000000e+00  -1.000000e+00 0.000000e+00 0.000000e+00
--------------------------------------------------------------------------------
