within Cosim;
model DCShuntMotor "DC shunt motor with constant field flux (Eqs. 3.19-3.22, Table 3.5)"
  parameter Real z(unit="1") = 100 "number of armature conductors";
  parameter Real poles(unit="1") = 8 "number of poles p";
  parameter Real a(unit="1") = 2 "number of parallel paths in the armature";
  parameter Real phi(unit="Wb") = 0.025 "flux per pole";
  parameter Real R_a(unit="Ohm") = 0.2 "armature resistance";
  parameter Real E_s(unit="V") = 48 "source voltage";
  input Real w(unit="rad/s") "shaft speed";
  output Real tau(unit="N.m") "shaft torque (Eq. 3.19)";
  output Real I_a(unit="A") "armature current (Eq. 3.21)";
  output Real E_b(unit="V") "back electromotive force (Eq. 3.22)";
  output Real P_el(unit="W") "electrical input power of the armature";
  output Real K_phi(unit="V.s") "torque constant times flux, z p phi/(2 pi a)";
equation
  K_phi = z*poles*phi/(2*3.141592653589793*a);
  // Eq. 3.22 with n = 60 w/(2 pi): E_b = z phi n p/(60 a) = K_phi w
  E_b = K_phi*w;
  I_a = (E_s - E_b)/R_a;
  tau = K_phi*I_a;
  P_el = E_s*I_a;
  annotation(Documentation(info="<html><p>The analytical motor of Section 3.9: armature inductance
neglected, so the torque is an algebraic function of speed; no-load speed E_s/K_phi = 30.16 rad/s
for Table 3.5. The shunt field is fed from the same source and its flux is a parameter; its
copper loss is not part of P_el.</p></html>"));
end DCShuntMotor;
