"""FMI layer: model descriptions read once (`description`), FMI 2/3 instances behind one call choke
point (`instance`), and the coupling plan checked against the descriptions (`plan`)."""
