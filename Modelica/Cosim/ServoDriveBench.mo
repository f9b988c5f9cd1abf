within Cosim;
model ServoDriveBench "Test bench: servo drive accelerating an inertia against a constant load torque"
  parameter Real J(unit="kg.m2") = 0.005 "load inertia";
  parameter Real tau_load(unit="N.m") = 2 "load torque";
  output Real w(unit="rad/s", start=0) "shaft speed";
  output Real tau(unit="N.m") "motor torque";
  output Real w_ref(unit="rad/s") "speed reference";
  output Real P_el(unit="W") "electrical input power";
  Cosim.ServoDrive drive(accel=1e6, w_target=100);
equation
  drive.w = w;
  tau = drive.tau;
  w_ref = drive.w_ref;
  P_el = drive.P_el;
  J*der(w) = drive.tau - tau_load;
  annotation(Documentation(info="<html><p>A speed step of 100 rad/s.</p></html>"));
end ServoDriveBench;
