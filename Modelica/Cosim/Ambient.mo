within Cosim;
model Ambient "Source of atmospheric pressure and temperature (Table 5.1 component 7)"
  parameter Real p_amb(unit="Pa") = 101300 "ambient pressure (absolute)";
  parameter Real T_amb(unit="K") = 293.15 "ambient temperature";
  output Real p(unit="Pa") "pressure at the port";
  output Real T(unit="K") "temperature at the port";
equation
  p = p_amb;
  T = T_amb;
  annotation(Documentation(info="<html><p>Constant pressure and temperature source.</p></html>"));
end Ambient;
