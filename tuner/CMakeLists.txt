# tuner: optimisation jobs over state-machine parameters, model calibration and rulebase
# training (NLopt, GA search, Ipopt). Its issue fills it; the target exists now so that the
# dependency direction plant <- control <- tuner <- server <- clients is fixed from the start.
add_library(kurmet_tuner INTERFACE)
target_link_libraries(kurmet_tuner INTERFACE kurmet_control)
