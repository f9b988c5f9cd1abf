within Cosim;
model ReliefValve "Pressure relief valve with a mass flow pressure gradient (Eqs. 5.6-5.7)"
  parameter Real p_crack(unit="Pa") = 8.7e5 "relief cracking pressure difference";
  parameter Real G(unit="kg/(s.Pa)") = 1e-7 "mass flow rate pressure gradient (10 g/s/bar)";
  input Real p_in(unit="Pa") "upstream pressure";
  input Real p_out(unit="Pa") "downstream pressure";
  output Real mdot(unit="kg/s") "relieved mass flow (>= 0)";
equation
  mdot = G*max(p_in - p_out - p_crack, 0);
  annotation(Documentation(info="<html><p>Closed while p_in - p_out does not exceed the cracking
pressure; above it the flow is G (p_in - p_out - p_crack) (Eq. 5.7).</p></html>"));
end ReliefValve;
