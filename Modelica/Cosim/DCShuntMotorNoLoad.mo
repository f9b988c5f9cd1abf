within Cosim;
model DCShuntMotorNoLoad "Test bench: DC shunt motor accelerating a rotor inertia without load"
  parameter Real J(unit="kg.m2") = 0.01 "rotor inertia";
  output Real w(unit="rad/s", start=0) "shaft speed";
  output Real tau(unit="N.m") "motor torque";
  Cosim.DCShuntMotor motor;
equation
  motor.w = w;
  tau = motor.tau;
  J*der(w) = motor.tau;
  annotation(Documentation(info="<html><p>Reaches the no-load speed E_s/K_phi.</p></html>"));
end DCShuntMotorNoLoad;
