within Cosim;
model ServoDrive "Servo drive: PI speed loop, torque limit, PM motor, DC bus with regenerative braking resistor"
  parameter Real w_target(unit="rad/s") = 187.13 "motor speed reference after the ramp (1787 rpm)";
  parameter Real accel(unit="rad/s2") = 100 "speed reference ramp";
  parameter Real Kp(unit="N.m.s/rad") = 2 "proportional gain of the speed loop";
  parameter Real Ti(unit="s") = 0.05 "integral time of the speed loop";
  parameter Real tau_max(unit="N.m") = 20 "torque (current) limit";
  parameter Real K_t(unit="N.m/A") = 1.2 "motor torque constant";
  parameter Real R_motor(unit="Ohm") = 0.8 "motor winding resistance (copper loss I^2 R)";
  parameter Real eta_inverter(unit="1") = 0.97 "inverter efficiency";
  parameter Real P_idle(unit="W") = 20 "standby losses of drive electronics";
  parameter Real C_bus(unit="F") = 1e-3 "DC bus capacitance";
  parameter Real V_bus_nominal(unit="V") = 560 "DC bus voltage held by the rectifier";
  parameter Real G_rectifier(unit="A/V") = 50 "rectifier charging conductance below nominal voltage";
  parameter Real V_brake(unit="V") = 700 "braking chopper threshold";
  parameter Real R_brake(unit="Ohm") = 50 "regenerative braking resistor";
  parameter Real ratio(unit="1") = 1 "belt and pulley speed ratio, motor speed / load shaft speed (ideal)";
  input Real w(unit="rad/s") "load shaft speed (the crank)";
  output Real tau(unit="N.m") "torque on the load shaft";
  output Real w_motor(unit="rad/s") "motor shaft speed";
  output Real tau_motor(unit="N.m") "motor shaft torque";
  output Real w_ref(unit="rad/s") "speed reference";
  output Real I_motor(unit="A") "motor current";
  output Real e_int(unit="rad", start=0) "integral of the speed error";
  output Real V_bus(unit="V", start=560) "DC bus voltage";
  output Real P_motor(unit="W") "electrical power into the motor";
  output Real P_brake(unit="W") "power dissipated in the braking resistor";
  output Real P_el(unit="W") "electrical input (active) power from the mains";
protected
  Real tau_cmd(unit="N.m") "unlimited torque command";
  Real P_dc(unit="W") "power drawn from the DC bus by the inverter";
equation
  w_motor = ratio*w;
  w_ref = min(accel*time, w_target);
  tau_cmd = Kp*((w_ref - w_motor) + e_int/Ti);
  tau_motor = min(max(tau_cmd, -tau_max), tau_max);
  tau = ratio*tau_motor;
  // conditional integration (anti-windup): integrate only while the command is not saturated
  // noEvent: the anti-windup switch and the bus power's sign are evaluated continuously (the committed
  // servo runs, Table 5.9); without it each relation would be an FMI event indicator
  der(e_int) = if noEvent(abs(tau_cmd) < tau_max or tau_cmd*(w_ref - w_motor) < 0) then w_ref - w_motor else 0;
  I_motor = tau_motor/K_t;
  P_motor = tau_motor*w_motor + R_motor*I_motor^2;
  P_dc = if noEvent(P_motor > 0) then P_motor/eta_inverter else P_motor*eta_inverter;
  P_el = G_rectifier*max(V_bus_nominal - V_bus, 0)*V_bus_nominal + P_idle;
  P_brake = max(V_bus - V_brake, 0)*V_bus/R_brake;
  C_bus*V_bus*der(V_bus) = P_el - P_idle - P_dc - P_brake;
  annotation(Documentation(info="<html><p>A PI speed controller with conditional-integration
anti-windup commands the motor torque, limited to tau_max. The inverter draws P_motor/eta from the
DC bus when motoring and returns eta P_motor when braking; the diode rectifier only charges the bus
(below V_bus_nominal), so regenerated energy raises the bus voltage until the chopper dumps it into
R_brake. P_el is the active power drawn from the mains. An ideal belt and pulley of speed ratio
`ratio` connects the motor to the load shaft (input w, output tau); the speed reference is the
motor's.</p></html>"));
end ServoDrive;
