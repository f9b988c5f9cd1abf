within Cosim;
model InductionMotorVFD "Three-phase induction motor on a V/f variable-frequency drive with a frequency ramp"
  parameter Real pole_pairs(unit="1") = 2 "pole pairs";
  parameter Real f_rated(unit="Hz") = 50 "rated frequency";
  parameter Real V_rated(unit="V") = 230 "rated phase voltage (rms)";
  parameter Real R_s(unit="Ohm") = 1.5 "stator resistance (copper loss only; V/f keeps the flux)";
  parameter Real R_r(unit="Ohm") = 1.2 "rotor resistance referred to the stator";
  parameter Real L_sigma(unit="H") = 0.015 "total leakage inductance";
  parameter Real f_target(unit="Hz") = 50 "VFD frequency after the ramp";
  parameter Real f_start(unit="Hz") = 0 "VFD frequency at t = 0";
  parameter Real ramp(unit="Hz/s") = 10 "VFD frequency ramp rate";
  parameter Real ratio(unit="1") = 1 "belt and pulley speed ratio, motor speed / load shaft speed (ideal)";
  input Real w(unit="rad/s") "load shaft speed (the crank)";
  output Real tau(unit="N.m") "torque on the load shaft";
  output Real w_motor(unit="rad/s") "motor shaft speed";
  output Real tau_motor(unit="N.m") "motor shaft torque";
  output Real f(unit="Hz") "supply frequency";
  output Real w_sync(unit="rad/s") "synchronous shaft speed";
  output Real slip(unit="1") "slip (w_sync - w)/w_sync";
  output Real I_r(unit="A") "rotor phase current (rms)";
  output Real P_el(unit="W") "electrical input power (air-gap power plus stator copper loss)";
protected
  Real psi(unit="Wb") "stator flux linkage, V/(2 pi f), constant under V/f";
  Real w_slip(unit="rad/s") "electrical slip angular frequency";
equation
  f = min(f_start + ramp*time, f_target);
  psi = V_rated/(2*3.141592653589793*f_rated);
  w_sync = 2*3.141592653589793*f/pole_pairs;
  w_motor = ratio*w;
  w_slip = 2*3.141592653589793*f - pole_pairs*w_motor;
  slip = (w_sync - w_motor)/max(w_sync, 1e-6);
  // steady-state equivalent circuit with the stator resistance neglected in the flux path:
  // T = 3 p psi^2 R_r w_slip/(R_r^2 + (w_slip L_sigma)^2), valid at any frequency
  tau_motor = 3*pole_pairs*psi^2*R_r*w_slip/(R_r^2 + (w_slip*L_sigma)^2);
  tau = ratio*tau_motor;
  I_r = psi*abs(w_slip)/sqrt(R_r^2 + (w_slip*L_sigma)^2);
  P_el = tau_motor*2*3.141592653589793*f/pole_pairs + 3*R_s*I_r^2;
  annotation(Documentation(info="<html><p>Constant-flux (V/f) operation: the drive ramps the
frequency linearly to f_target and keeps V/f at its rated value, so the torque depends on the
slip frequency only. The motor runs just below synchronous speed; its slip grows with load.
Electrical power = air-gap power (torque x synchronous speed) + stator copper loss. An ideal belt
and pulley of speed ratio `ratio` connects the motor to the load shaft (input w, output tau).</p></html>"));
end InductionMotorVFD;
