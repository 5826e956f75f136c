//! The light's parameters on the parameter server (`~green_s`, `~red_s`,
//! `~mode`): read whatever their type, and written back to show the plan
//! in force.

use ros_glue::node::set_param;
use ros_glue::xml_rpc::Value;

use crate::light::{ParamValue, Params, GREEN_PARAM, MODE_PARAM, RED_PARAM};
use crate::PlanConfig;

/// A parameter as the server holds it, whatever its type.
pub(super) fn read_param(name: &str) -> ParamValue {
    let Some(p) = rosrust::param(name) else {
        return ParamValue::Missing;
    };
    // A parameter that is not set answers with an error.
    match p.get_raw() {
        Ok(Value::Int(i)) => ParamValue::Number(f64::from(i)),
        Ok(Value::Double(x)) => ParamValue::Number(x),
        Ok(Value::String(s)) => ParamValue::Text(s),
        Ok(Value::Bool(b)) => ParamValue::Other(format!("{b} (a bool)")),
        Ok(other) => ParamValue::Other(format!("{other:?}")),
        Err(_) => ParamValue::Missing,
    }
}

pub(super) fn read_params() -> Params {
    Params {
        green_s: read_param(GREEN_PARAM),
        red_s: read_param(RED_PARAM),
        mode: read_param(MODE_PARAM),
    }
}

/// Show `cfg` in the parameters.
pub(super) fn write_params(cfg: &PlanConfig) {
    let results = [
        set_param(GREEN_PARAM, &cfg.green_s),
        set_param(RED_PARAM, &cfg.red_s),
        set_param(MODE_PARAM, &cfg.mode.name()),
    ];
    for e in results.into_iter().filter_map(Result::err) {
        tracing::warn!("{e:#}");
    }
}
