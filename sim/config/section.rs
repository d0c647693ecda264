//! Deserializing a pass-through scenario table into a typed section, with the dotted key of
//! whatever is wrong so the caller can point at file, line and column.

use serde::de::DeserializeOwned;
use std::fmt;

/// What is wrong with a section: the dotted key and what would be valid.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SectionError {
    pub key: String,
    pub message: String,
}

impl SectionError {
    pub fn new(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self { key: key.into(), message: message.into() }
    }
}

impl fmt::Display for SectionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "key '{}': {}", self.key, self.message)
    }
}

/// Deserializes `table` (the content of `[section]`) into `T`.
pub fn from_section<T: DeserializeOwned>(
    table: &toml::Table,
    section: &str,
) -> Result<T, SectionError> {
    toml::Value::Table(table.clone()).try_into().map_err(|e: toml::de::Error| {
        let msg = e.message().to_string();
        let key = located_key::<T>(table)
            .or_else(|| unknown_field_name(&msg))
            .or_else(|| unknown_variant_key(table, &msg))
            .map(|f| format!("{section}.{f}"))
            .unwrap_or_else(|| section.to_string());
        SectionError::new(key, msg)
    })
}

/// The dotted key (below the section) of what fails to deserialize, found by writing the table
/// back as TOML text and reading it again with spans: an error deep inside a sub-table (a wrong
/// type of `[channel.budget] deadline_ms`) is then named by its own key, not by the section.
fn located_key<T: DeserializeOwned>(table: &toml::Table) -> Option<String> {
    let text = toml::to_string(table).ok()?;
    let err = toml::from_str::<T>(&text).err()?;
    let span = err.span()?;
    let doc = toml_edit::ImDocument::parse(text.as_str()).ok()?;
    let key = crate::scenario::Locator::new(&doc).path_at(span.start);
    (!key.is_empty()).then_some(key)
}

/// The field named by serde's "unknown field `x`" message.
fn unknown_field_name(msg: &str) -> Option<String> {
    let rest = msg.strip_prefix("unknown field `")?;
    rest.split('`').next().map(str::to_string)
}

/// The key whose string value serde's "unknown variant `x`" message names (a registry name
/// that is not known), searched among the section's own keys.
fn unknown_variant_key(table: &toml::Table, msg: &str) -> Option<String> {
    let rest = msg.strip_prefix("unknown variant `")?;
    let name = rest.split('`').next()?;
    table.iter().find(|(_, v)| v.as_str() == Some(name)).map(|(k, _)| k.clone())
}

#[cfg(test)]
mod tests {
    use crate::config::MessagesConfig;

    #[test]
    fn unknown_field_is_named() {
        let t: toml::Table = toml::from_str("beacons = true\nbeacon_hz = 3").unwrap();
        let e = MessagesConfig::from_table(&t).unwrap_err();
        assert_eq!(e.key, "messages.beacon_hz");
        assert!(e.message.contains("beacon_rate_hz"), "{}", e.message);
    }

    #[test]
    fn wrong_type_in_a_sub_table_is_named_by_its_own_key() {
        let t: toml::Table = toml::from_str("model = \"80211p\"\n[budget]\ndeadline_ms = true")
            .expect("test table parses");
        let e = crate::config::channel::channel(&t).expect_err("a boolean deadline");
        assert_eq!(e.key, "channel.budget.deadline_ms", "{}", e.message);
        let t: toml::Table = toml::from_str("[budget]\nbogus_xyz = 1").expect("test table parses");
        let e = crate::config::channel::channel(&t).expect_err("an unknown key");
        assert_eq!(e.key, "channel.budget.bogus_xyz", "{}", e.message);
    }

    #[test]
    fn bad_value_is_named() {
        let t: toml::Table = toml::from_str("beacon_rate_hz = -1.0").unwrap();
        let e = MessagesConfig::from_table(&t).unwrap_err();
        assert_eq!(e.key, "messages.beacon_rate_hz");
    }
}
