within Cosim;
model ReliefValveSwitching "Relief valve of ReliefValve in a switching form: a discrete open/closed state with hysteresis (FMI state events)"
  parameter Real p_crack(unit="Pa") = 8.7e5 "relief cracking pressure difference";
  parameter Real G(unit="kg/(s.Pa)") = 1e-7 "mass flow rate pressure gradient (10 g/s/bar)";
  parameter Real dp_hysteresis(unit="Pa") = 200 "hysteresis band: opens above p_crack + band/2, closes below p_crack - band/2";
  input Real p_in(unit="Pa") "upstream pressure";
  input Real p_out(unit="Pa") "downstream pressure";
  output Real mdot(unit="kg/s") "relieved mass flow (>= 0)";
  Real open(unit="1", start=0, fixed=true) "1 open, 0 closed; changes only at events";
protected
  Real dp(unit="Pa") "pressure difference above cracking";
equation
  der(open) = 0;
  dp = p_in - p_out - p_crack;
  mdot = open*G*max(dp, 0);
  when dp > dp_hysteresis/2 then
    reinit(open, 1);
  elsewhen dp < -dp_hysteresis/2 then
    reinit(open, 0);
  end when;
  annotation(Documentation(info="<html><p>Eq. 5.7 of ReliefValve with a discrete state that opens above
the cracking pressure plus half the hysteresis band and closes below it minus half the band (FMI state
events).</p></html>"));
end ReliefValveSwitching;
