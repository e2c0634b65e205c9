//! LC-RPIM meshfree frictional contact.
#![forbid(unsafe_code)]
