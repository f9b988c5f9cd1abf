within ;
package Cosim "Pneumatics and electric drives of the cosim studies (plain Modelica, SI units, no MSL)"
  annotation(Documentation(info="<html>
<p>Models of the dissertation's application studies, exported to FMI 3.0 Model Exchange FMUs by
<code>cosim build-fmus</code>. Every model is causal: inputs are set by the co-simulation master
(piston position and velocity, shaft speed), outputs feed the mechanism (piston force, shaft
torque). Pressures are absolute [Pa], temperatures [K], mass flows [kg/s].</p>
<p>Gas: ideal gas with constant specific heats, R and gamma as parameters (cosim sets them from
CoolProp air at the scenario's ambient state).</p>
</html>"));
end Cosim;
