# FCS parameters (tuned in MaxQ on the example; see docs/example-multi-engine.md)
P = dict(
  pitch_G=1.5, pitch_Kw=1.0, pitch_a=0.3, pitch_Knz=-0.0010, pitch_ro_w=6.0, pitch_ro_z=0.6, nz_tau=0.5,
  roll_G=1.0, roll_Kphi=0.40, roll_ro_w=6.0, roll_ro_z=0.6,
  yaw_G=1.5, yaw_Kw=1.0, yaw_a=0.3, yaw_Kny=0.0010, yaw_ro_w=6.0, yaw_ro_z=0.6, ny_tau=0.5,
)
