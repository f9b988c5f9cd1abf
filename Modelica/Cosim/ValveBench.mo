within Cosim;
model ValveBench "Test bench: a check valve and a relief valve between prescribed pressures"
  parameter Real Cv(unit="1") = 22 "check valve flow coefficient";
  parameter Real p_crack(unit="Pa") = 0.2e5 "check valve cracking pressure";
  parameter Real p_max(unit="Pa") = 1e5 "check valve maximum opening pressure";
  parameter Real p_crack_relief(unit="Pa") = 8.7e5 "relief cracking pressure";
  parameter Real G(unit="kg/(s.Pa)") = 1e-7 "relief mass flow gradient";
  parameter Real T_in(unit="K") = 293.15 "upstream temperature";
  input Real p_in(unit="Pa") "upstream pressure";
  input Real p_out(unit="Pa") "downstream pressure";
  output Real opening(unit="1") "check valve opening";
  output Real mdot_check(unit="kg/s") "check valve flow";
  output Real mdot_relief(unit="kg/s") "relief valve flow";
  Cosim.CheckValve check(Cv=Cv, p_crack=p_crack, p_max=p_max);
  Cosim.ReliefValve relief(p_crack=p_crack_relief, G=G);
equation
  check.p_in = p_in;
  check.T_in = T_in;
  check.p_out = p_out;
  relief.p_in = p_in;
  relief.p_out = p_out;
  opening = check.opening;
  mdot_check = check.mdot;
  mdot_relief = relief.mdot;
  annotation(Documentation(info="<html><p>Static valve characteristics for tests.</p></html>"));
end ValveBench;
