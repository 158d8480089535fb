//! The conformance tests of one standard, instantiated by its shell with its adapter. Apart from
//! the harness (`super`) so that the harness's file names none of the generators that use it.

/// The tests of a standard, from its adapter: the property tests
/// ([`super::properties::random_sequences_keep_the_properties`]) through its ABI.
macro_rules! conformance_tests {
    ($abi:ty) => {
        /// Random call sequences through this standard's ABI keep the properties of
        /// `conformance::properties`.
        #[test]
        fn random_sequences_keep_the_properties() {
            $crate::fmi::conformance::properties::random_sequences_keep_the_properties::<$abi>();
        }
    };
}
pub(crate) use conformance_tests;
