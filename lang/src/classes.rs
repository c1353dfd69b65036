//! CLIPS's system classes and their hierarchy, for method parameter restrictions: which
//! class a restriction names, whether one class is a subclass of another.

/// Each system class with its direct superclasses, in CLIPS's order of definition.
const HIERARCHY: [(&str, &[&str]); 16] = [
    ("OBJECT", &[]),
    ("PRIMITIVE", &["OBJECT"]),
    ("USER", &["OBJECT"]),
    ("NUMBER", &["PRIMITIVE"]),
    ("INTEGER", &["NUMBER"]),
    ("FLOAT", &["NUMBER"]),
    ("LEXEME", &["PRIMITIVE"]),
    ("SYMBOL", &["LEXEME"]),
    ("STRING", &["LEXEME"]),
    ("MULTIFIELD", &["PRIMITIVE"]),
    ("ADDRESS", &["PRIMITIVE"]),
    ("EXTERNAL-ADDRESS", &["ADDRESS"]),
    ("FACT-ADDRESS", &["ADDRESS"]),
    ("INSTANCE", &["PRIMITIVE"]),
    ("INSTANCE-ADDRESS", &["INSTANCE", "ADDRESS"]),
    ("INSTANCE-NAME", &["INSTANCE"]),
];

/// The direct superclasses of a system class (none for an unknown name).
pub fn direct_superclasses(class: &str) -> &'static [&'static str] {
    HIERARCHY
        .iter()
        .find(|(name, _)| *name == class)
        .map(|(_, supers)| *supers)
        .unwrap_or(&[])
}

/// Whether `class` is `ancestor` or inherits from it.
pub fn is_a(class: &str, ancestor: &str) -> bool {
    class == ancestor || direct_superclasses(class).iter().any(|s| is_a(s, ancestor))
}

/// Whether `class` is a proper subclass of `ancestor`.
pub fn is_subclass(class: &str, ancestor: &str) -> bool {
    class != ancestor && is_a(class, ancestor)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hierarchy_is_clips_s() {
        assert!(is_subclass("INTEGER", "NUMBER"));
        assert!(is_subclass("INSTANCE-ADDRESS", "ADDRESS"));
        assert!(is_subclass("SYMBOL", "OBJECT"));
        assert!(!is_subclass("INSTANCE-NAME", "SYMBOL"));
        assert!(!is_subclass("NUMBER", "NUMBER"));
    }
}
