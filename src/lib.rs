//! LC-RPIM meshfree frictional contact.
#![forbid(unsafe_code)]

pub mod contact;
