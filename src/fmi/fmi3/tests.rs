//! Tests of the FMI 3 shell: every exported function has the signature of the official headers
//! (bindgen's `fmi3XxxTYPE` in fmi-sys), and the value references map back to FMI 2's.

use super::abi::*;
use fmi_sys::fmi3 as h;

#[test]
fn exported_signatures_are_the_headers() {
    let _: h::fmi3InstantiateCoSimulationTYPE = Some(fmi3InstantiateCoSimulation);
    let _: h::fmi3InstantiateModelExchangeTYPE = Some(fmi3InstantiateModelExchange);
    let _: h::fmi3InstantiateScheduledExecutionTYPE = Some(fmi3InstantiateScheduledExecution);
    let _: h::fmi3ActivateModelPartitionTYPE = Some(fmi3ActivateModelPartition);
    let _: h::fmi3CompletedIntegratorStepTYPE = Some(fmi3CompletedIntegratorStep);
    let _: h::fmi3DeserializeFMUStateTYPE = Some(fmi3DeserializeFMUState);
    let _: h::fmi3DoStepTYPE = Some(fmi3DoStep);
    let _: h::fmi3EnterConfigurationModeTYPE = Some(fmi3EnterConfigurationMode);
    let _: h::fmi3EnterContinuousTimeModeTYPE = Some(fmi3EnterContinuousTimeMode);
    let _: h::fmi3EnterEventModeTYPE = Some(fmi3EnterEventMode);
    let _: h::fmi3EnterInitializationModeTYPE = Some(fmi3EnterInitializationMode);
    let _: h::fmi3EnterStepModeTYPE = Some(fmi3EnterStepMode);
    let _: h::fmi3EvaluateDiscreteStatesTYPE = Some(fmi3EvaluateDiscreteStates);
    let _: h::fmi3ExitConfigurationModeTYPE = Some(fmi3ExitConfigurationMode);
    let _: h::fmi3ExitInitializationModeTYPE = Some(fmi3ExitInitializationMode);
    let _: h::fmi3FreeFMUStateTYPE = Some(fmi3FreeFMUState);
    let _: h::fmi3FreeInstanceTYPE = Some(fmi3FreeInstance);
    let _: h::fmi3GetAdjointDerivativeTYPE = Some(fmi3GetAdjointDerivative);
    let _: h::fmi3GetBinaryTYPE = Some(fmi3GetBinary);
    let _: h::fmi3GetBooleanTYPE = Some(fmi3GetBoolean);
    let _: h::fmi3GetClockTYPE = Some(fmi3GetClock);
    let _: h::fmi3GetContinuousStateDerivativesTYPE = Some(fmi3GetContinuousStateDerivatives);
    let _: h::fmi3GetContinuousStatesTYPE = Some(fmi3GetContinuousStates);
    let _: h::fmi3GetDirectionalDerivativeTYPE = Some(fmi3GetDirectionalDerivative);
    let _: h::fmi3GetEventIndicatorsTYPE = Some(fmi3GetEventIndicators);
    let _: h::fmi3GetFMUStateTYPE = Some(fmi3GetFMUState);
    let _: h::fmi3GetFloat32TYPE = Some(fmi3GetFloat32);
    let _: h::fmi3GetFloat64TYPE = Some(fmi3GetFloat64);
    let _: h::fmi3GetInt16TYPE = Some(fmi3GetInt16);
    let _: h::fmi3GetInt32TYPE = Some(fmi3GetInt32);
    let _: h::fmi3GetInt64TYPE = Some(fmi3GetInt64);
    let _: h::fmi3GetInt8TYPE = Some(fmi3GetInt8);
    let _: h::fmi3GetIntervalDecimalTYPE = Some(fmi3GetIntervalDecimal);
    let _: h::fmi3GetIntervalFractionTYPE = Some(fmi3GetIntervalFraction);
    let _: h::fmi3GetNominalsOfContinuousStatesTYPE = Some(fmi3GetNominalsOfContinuousStates);
    let _: h::fmi3GetNumberOfContinuousStatesTYPE = Some(fmi3GetNumberOfContinuousStates);
    let _: h::fmi3GetNumberOfEventIndicatorsTYPE = Some(fmi3GetNumberOfEventIndicators);
    let _: h::fmi3GetNumberOfVariableDependenciesTYPE = Some(fmi3GetNumberOfVariableDependencies);
    let _: h::fmi3GetOutputDerivativesTYPE = Some(fmi3GetOutputDerivatives);
    let _: h::fmi3GetShiftDecimalTYPE = Some(fmi3GetShiftDecimal);
    let _: h::fmi3GetShiftFractionTYPE = Some(fmi3GetShiftFraction);
    let _: h::fmi3GetStringTYPE = Some(fmi3GetString);
    let _: h::fmi3GetUInt16TYPE = Some(fmi3GetUInt16);
    let _: h::fmi3GetUInt32TYPE = Some(fmi3GetUInt32);
    let _: h::fmi3GetUInt64TYPE = Some(fmi3GetUInt64);
    let _: h::fmi3GetUInt8TYPE = Some(fmi3GetUInt8);
    let _: h::fmi3GetVariableDependenciesTYPE = Some(fmi3GetVariableDependencies);
    let _: h::fmi3GetVersionTYPE = Some(fmi3GetVersion);
    let _: h::fmi3ResetTYPE = Some(fmi3Reset);
    let _: h::fmi3SerializeFMUStateTYPE = Some(fmi3SerializeFMUState);
    let _: h::fmi3SerializedFMUStateSizeTYPE = Some(fmi3SerializedFMUStateSize);
    let _: h::fmi3SetBinaryTYPE = Some(fmi3SetBinary);
    let _: h::fmi3SetBooleanTYPE = Some(fmi3SetBoolean);
    let _: h::fmi3SetClockTYPE = Some(fmi3SetClock);
    let _: h::fmi3SetContinuousStatesTYPE = Some(fmi3SetContinuousStates);
    let _: h::fmi3SetDebugLoggingTYPE = Some(fmi3SetDebugLogging);
    let _: h::fmi3SetFMUStateTYPE = Some(fmi3SetFMUState);
    let _: h::fmi3SetFloat32TYPE = Some(fmi3SetFloat32);
    let _: h::fmi3SetFloat64TYPE = Some(fmi3SetFloat64);
    let _: h::fmi3SetInt16TYPE = Some(fmi3SetInt16);
    let _: h::fmi3SetInt32TYPE = Some(fmi3SetInt32);
    let _: h::fmi3SetInt64TYPE = Some(fmi3SetInt64);
    let _: h::fmi3SetInt8TYPE = Some(fmi3SetInt8);
    let _: h::fmi3SetIntervalDecimalTYPE = Some(fmi3SetIntervalDecimal);
    let _: h::fmi3SetIntervalFractionTYPE = Some(fmi3SetIntervalFraction);
    let _: h::fmi3SetShiftDecimalTYPE = Some(fmi3SetShiftDecimal);
    let _: h::fmi3SetShiftFractionTYPE = Some(fmi3SetShiftFraction);
    let _: h::fmi3SetStringTYPE = Some(fmi3SetString);
    let _: h::fmi3SetTimeTYPE = Some(fmi3SetTime);
    let _: h::fmi3SetUInt16TYPE = Some(fmi3SetUInt16);
    let _: h::fmi3SetUInt32TYPE = Some(fmi3SetUInt32);
    let _: h::fmi3SetUInt64TYPE = Some(fmi3SetUInt64);
    let _: h::fmi3SetUInt8TYPE = Some(fmi3SetUInt8);
    let _: h::fmi3TerminateTYPE = Some(fmi3Terminate);
    let _: h::fmi3UpdateDiscreteStatesTYPE = Some(fmi3UpdateDiscreteStates);
}

#[test]
fn value_references_map_back_by_type() {
    assert_eq!(to_fmi2(INTEGER_OFFSET + 7, INTEGER_OFFSET), 7);
    assert_eq!(to_fmi2(BOOLEAN_OFFSET + 3, BOOLEAN_OFFSET), 3);
    // A reference of another type is no reference of this one.
    assert_eq!(to_fmi2(5, INTEGER_OFFSET), u32::MAX);
    assert_eq!(to_fmi2(BOOLEAN_OFFSET + 3, INTEGER_OFFSET), u32::MAX);
}
