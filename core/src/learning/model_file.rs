//! Reading a model file so that a broken one says what is wrong in the file's own terms: a JSON
//! error names the line, the column and the field path (`layers[0].inputs`) with what was expected
//! in plain words, and the numbers of the trees (which `smartcore` keeps private) are checked on the
//! file's JSON, so that a tree pointing nowhere is refused before a prediction could panic on it.

use super::LearnError;
use super::features::N_FEATURES;
use serde_json::Value;

/// A serde error of `text` as [`LearnError::ModelFormat`]: line, column, the path of the field at
/// that place and the problem in plain words.
pub(crate) fn format_error(text: &str, e: &serde_json::Error) -> LearnError {
    let (line, column) = (e.line(), e.column());
    LearnError::ModelFormat {
        line,
        column,
        path: path_at(text, line, column),
        problem: plain(&e.to_string(), e.classify()),
    }
}

/// The field path (`scaler.inputs[2].std`) of the value around `line`:`column` (1-based, as
/// serde_json counts them: bytes within the line), empty at the top level.
pub(crate) fn path_at(text: &str, line: usize, column: usize) -> String {
    let start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    let mut end = (start + column).min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    enum Frame {
        Object {
            key: Option<String>,
            awaiting_key: bool,
        },
        Array {
            index: usize,
        },
    }
    let mut stack: Vec<Frame> = Vec::new();
    let mut chars = text[..end].chars();
    while let Some(c) = chars.next() {
        match c {
            '{' => stack.push(Frame::Object {
                key: None,
                awaiting_key: true,
            }),
            '[' => stack.push(Frame::Array { index: 0 }),
            '}' | ']' => {
                stack.pop();
            }
            ',' => match stack.last_mut() {
                Some(Frame::Array { index }) => *index += 1,
                Some(Frame::Object { awaiting_key, .. }) => *awaiting_key = true,
                None => {}
            },
            ':' => {
                if let Some(Frame::Object { awaiting_key, .. }) = stack.last_mut() {
                    *awaiting_key = false;
                }
            }
            '"' => {
                let mut s = String::new();
                let mut closed = false;
                while let Some(c) = chars.next() {
                    match c {
                        '\\' => {
                            chars.next();
                        }
                        '"' => {
                            closed = true;
                            break;
                        }
                        c => s.push(c),
                    }
                }
                if closed
                    && let Some(Frame::Object { key, awaiting_key }) = stack.last_mut()
                    && *awaiting_key
                {
                    *key = Some(s);
                }
            }
            _ => {}
        }
    }
    let mut path = String::new();
    for frame in &stack {
        match frame {
            Frame::Object { key: Some(k), .. } => {
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(k);
            }
            Frame::Object { key: None, .. } => {}
            Frame::Array { index } => path.push_str(&format!("[{index}]")),
        }
    }
    path
}

/// serde's message (`invalid value: integer `1000000000000`, expected usize`) in plain words
/// (`1000000000000 is out of range: expected a whole number from 0 to …`), without its position.
fn plain(message: &str, category: serde_json::error::Category) -> String {
    use serde_json::error::Category;
    let message = match message.rfind(" at line ") {
        Some(i) => &message[..i],
        None => message,
    };
    if category == Category::Eof {
        return "the file ends in the middle of the model (cut short?)".into();
    }
    if category == Category::Syntax {
        return match message {
            "number out of range" => {
                "a number too large to read (a weight or bias is at most 3.4e38, any other \
                 number at most 1.8e308)"
                    .into()
            }
            "recursion limit exceeded" => "the JSON is nested too deeply for a model".into(),
            m => format!("this is not valid JSON ({m})"),
        };
    }
    if let Some(rest) = message.strip_prefix("invalid type: ")
        && let Some((found, expected)) = rest.split_once(", expected ")
    {
        return format!(
            "found {}, expected {}",
            found_words(found),
            expected_words(expected)
        );
    }
    if let Some(rest) = message.strip_prefix("invalid value: ")
        && let Some((found, expected)) = rest.split_once(", expected ")
    {
        return format!(
            "{} is out of range: expected {}",
            found_value(found),
            expected_words(expected)
        );
    }
    if let Some(rest) = message.strip_prefix("invalid length ")
        && let Some((found, expected)) = rest.split_once(", expected ")
    {
        return format!(
            "a list of {found} values, expected {}",
            expected_words(expected)
        );
    }
    if let Some(field) = message.strip_prefix("missing field ") {
        return format!("the field {field} is missing");
    }
    if let Some(field) = message.strip_prefix("duplicate field ") {
        return format!("the field {field} is given twice");
    }
    if let Some(rest) = message.strip_prefix("unknown variant ") {
        return format!("unknown name {}", rest.replace(", expected", ": expected"));
    }
    message.to_string()
}

/// What serde found (`string "abc"`, `integer `5``, `null`) in words.
fn found_words(found: &str) -> String {
    let value = |prefix: &str| found.strip_prefix(prefix).map(|v| v.trim_matches('`'));
    if let Some(v) = value("string ") {
        format!("the text {v}")
    } else if let Some(v) = value("integer ").or_else(|| value("floating point ")) {
        format!("the number {v}")
    } else if let Some(v) = value("boolean ") {
        v.to_string()
    } else {
        match found {
            "null" => "null (no value)".into(),
            "map" => "an object { … }".into(),
            "sequence" => "a list [ … ]".into(),
            other => other.into(),
        }
    }
}

/// The rejected value of an `invalid value` message, without serde's type word.
fn found_value(found: &str) -> String {
    found
        .split_once(' ')
        .map_or(found, |(_, v)| v)
        .trim_matches('`')
        .to_string()
}

/// What serde expected (`usize`, `f32`, `a sequence`, `struct DenseLayer`) in words.
fn expected_words(expected: &str) -> String {
    let whole = |max: u64| format!("a whole number from 0 to {max}");
    match expected {
        "usize" => whole(usize::MAX as u64),
        "u64" => whole(u64::MAX),
        "u32" => whole(u64::from(u32::MAX)),
        "u16" => whole(u64::from(u16::MAX)),
        "u8" => whole(u64::from(u8::MAX)),
        "i64" | "i32" | "i16" | "i8" | "isize" => "a whole number".into(),
        "f32" | "f64" => "a number".into(),
        "a sequence" => "a list [ … ]".into(),
        "a boolean" => "true or false".into(),
        "a string" => "a text in quotes".into(),
        e if e.starts_with("struct ") || e == "a map" => "an object { … }".into(),
        e if e.starts_with("an array of length ") => {
            format!("{} values", &e["an array of length ".len()..])
        }
        e => e.to_string(),
    }
}

/// A part of the model file that cannot be used.
fn bad(field: impl Into<String>, value: Option<String>, problem: impl Into<String>) -> LearnError {
    LearnError::ModelField {
        field: field.into(),
        value: value.map(|v| v.chars().take(40).collect()),
        problem: problem.into(),
    }
}

/// The JSON value at `key` of `v`, refused when it is missing or `null` (an untrained part).
fn part<'a>(v: &'a Value, path: &str, key: &str, what: &str) -> Result<&'a Value, LearnError> {
    match v.get(key) {
        Some(Value::Null) | None => Err(bad(
            join(path, key),
            None,
            format!("{what} is missing (the model was not trained?)"),
        )),
        Some(x) => Ok(x),
    }
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

/// A non-empty list at `key`.
fn list<'a>(v: &'a Value, path: &str, key: &str, what: &str) -> Result<&'a [Value], LearnError> {
    match part(v, path, key, what)? {
        Value::Array(items) if !items.is_empty() => Ok(items.as_slice()),
        Value::Array(_) => Err(bad(
            join(path, key),
            Some("[]".into()),
            format!("{what} is empty"),
        )),
        other => Err(bad(
            join(path, key),
            Some(other.to_string()),
            format!("{what} must be a list"),
        )),
    }
}

/// The feature a split looks at: one of the five.
fn feature(node: &Value, path: &str, key: &str) -> Result<(), LearnError> {
    match node.get(key).and_then(Value::as_u64) {
        Some(f) if (f as usize) < N_FEATURES => Ok(()),
        _ => Err(bad(
            join(path, key),
            node.get(key).map(Value::to_string),
            format!(
                "a split's feature must be 0 to {} (one of the five)",
                N_FEATURES - 1
            ),
        )),
    }
}

/// A split's threshold: a number (`null` would send every row the same way without saying so).
fn threshold(node: &Value, path: &str, key: &str) -> Result<(), LearnError> {
    match node.get(key) {
        Some(Value::Number(_)) => Ok(()),
        other => Err(bad(
            join(path, key),
            other.map(Value::to_string),
            "a split's threshold must be a finite number",
        )),
    }
}

/// A leaf value or an output: a number.
fn number(node: &Value, path: &str, key: &str, what: &str) -> Result<(), LearnError> {
    match node.get(key) {
        Some(Value::Number(_)) => Ok(()),
        other => Err(bad(
            join(path, key),
            other.map(Value::to_string),
            format!("{what} must be a finite number"),
        )),
    }
}

/// The random forest of a model file (`forest.forest_regressor.trees[i].nodes[j]`): every node's
/// children lie after it in its tree (so every path ends in a leaf), splits look at one of the
/// five features with a numeric threshold, and every output is a number.
pub(crate) fn check_forest(model: &Value) -> Result<(), LearnError> {
    let forest = part(model, "", "forest", "the forest")?;
    let regressor = part(forest, "forest", "forest_regressor", "the forest")?;
    let base = "forest.forest_regressor";
    for (i, tree) in list(regressor, base, "trees", "the list of trees")?
        .iter()
        .enumerate()
    {
        let tree_path = format!("{base}.trees[{i}]");
        let nodes = list(tree, &tree_path, "nodes", "a tree's nodes")?;
        for (j, node) in nodes.iter().enumerate() {
            let path = format!("{tree_path}.nodes[{j}]");
            number(node, &path, "output", "a leaf's value")?;
            let child = |key: &str| -> Result<Option<u64>, LearnError> {
                match node.get(key) {
                    None | Some(Value::Null) => Ok(None),
                    Some(v) => match v.as_u64() {
                        Some(c) if c as usize > j && (c as usize) < nodes.len() => Ok(Some(c)),
                        _ => Err(bad(
                            join(&path, key),
                            Some(v.to_string()),
                            format!(
                                "a child must be a later node of the tree ({} to {})",
                                j + 1,
                                nodes.len() - 1
                            ),
                        )),
                    },
                }
            };
            match (child("true_child")?, child("false_child")?) {
                (None, None) => {}
                (Some(_), Some(_)) => {
                    feature(node, &path, "split_feature")?;
                    threshold(node, &path, "split_value")?;
                }
                _ => {
                    return Err(bad(
                        path,
                        None,
                        "a split needs both children (true_child and false_child), a leaf neither",
                    ));
                }
            }
        }
    }
    Ok(())
}

/// The boosted trees of a model file (`boosted.regressors[i]`, each node with `left`/`right`):
/// numeric base score and learning rate, splits on one of the five features with a numeric
/// threshold, both children or none, numeric leaf values.
pub(crate) fn check_boosting(model: &Value) -> Result<(), LearnError> {
    let boosted = part(model, "", "boosted", "the boosted trees")?;
    let parameters = part(boosted, "boosted", "parameters", "the boosting parameters")?;
    for key in ["base_score", "learning_rate"] {
        number(
            parameters,
            "boosted.parameters",
            key,
            "the boosting parameter",
        )?;
    }
    for (i, tree) in list(boosted, "boosted", "regressors", "the list of trees")?
        .iter()
        .enumerate()
    {
        boosted_node(tree, &format!("boosted.regressors[{i}]"))?;
    }
    Ok(())
}

fn boosted_node(node: &Value, path: &str) -> Result<(), LearnError> {
    number(node, path, "value", "a leaf's value")?;
    let child = |key: &str| match node.get(key) {
        None | Some(Value::Null) => None,
        Some(v) => Some(v),
    };
    match (child("left"), child("right")) {
        (None, None) => Ok(()),
        (Some(left), Some(right)) => {
            feature(node, path, "split_feature_idx")?;
            threshold(node, path, "threshold")?;
            boosted_node(left, &join(path, "left"))?;
            boosted_node(right, &join(path, "right"))
        }
        _ => Err(bad(
            path,
            None,
            "a split needs both children (left and right), a leaf neither",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_path_of_a_place_in_the_file() {
        let text = "{\"kind\": \"mlp\",\n \"layers\": [{\"inputs\": 5, \"bias\": [1, \"x\"]}],\n \"scaler\": {\"inputs\": [{\"mean\": 1";
        // After `"x"` on line 2.
        let col = text.lines().nth(1).unwrap().find("\"x\"").unwrap() + 3;
        assert_eq!(path_at(text, 2, col), "layers[0].bias[1]");
        let col = text.lines().nth(1).unwrap().find("5,").unwrap() + 1;
        assert_eq!(path_at(text, 2, col), "layers[0].inputs");
        assert_eq!(path_at(text, 1, 10), "kind");
        assert_eq!(path_at(text, 3, 100), "scaler.inputs[0].mean");
        assert_eq!(path_at(text, 1, 1), "");
        // Quotes, commas and brackets inside a text are no structure.
        assert_eq!(path_at("{\"a,[\\\"\": [1, 2", 1, 100), "a,[[1]");
    }

    #[test]
    fn serde_messages_in_plain_words() {
        use serde_json::error::Category::Data;
        assert_eq!(
            plain(
                "invalid value: integer `1000000000000`, expected u32 at line 1 column 9",
                Data
            ),
            "1000000000000 is out of range: expected a whole number from 0 to 4294967295"
        );
        assert_eq!(
            plain("invalid type: string \"abc\", expected f32", Data),
            "found the text \"abc\", expected a number"
        );
        assert_eq!(
            plain("invalid type: null, expected a sequence", Data),
            "found null (no value), expected a list [ … ]"
        );
        assert_eq!(
            plain("missing field `bias`", Data),
            "the field `bias` is missing"
        );
        assert_eq!(
            plain("invalid length 4, expected an array of length 5", Data),
            "a list of 4 values, expected 5 values"
        );
        assert_eq!(
            plain("EOF while parsing a list", serde_json::error::Category::Eof),
            "the file ends in the middle of the model (cut short?)"
        );
    }
}
