//! A minimal element tree of an XML document (elements and attributes; text, comments and the
//! declaration dropped): what the description's generators read and write.

use quick_xml::events::Event;
use quick_xml::Reader;
use std::fmt::Write as _;

/// One element: its name, its attributes in document order, its child elements.
#[derive(Clone, Debug, Default)]
pub struct Element {
    pub name: String,
    pub attributes: Vec<(String, String)>,
    pub children: Vec<Element>,
    /// Text content (written, not read: the source's elements carry none).
    pub text: Option<String>,
}

impl Element {
    pub fn new(name: &str) -> Element {
        Element {
            name: name.to_string(),
            ..Element::default()
        }
    }

    /// The value of the attribute `key`.
    pub fn get(&self, key: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// Sets `key` (in place if present, else appended).
    pub fn set(&mut self, key: &str, value: &str) {
        match self.attributes.iter_mut().find(|(k, _)| k == key) {
            Some(slot) => slot.1 = value.to_string(),
            None => self.attributes.push((key.to_string(), value.to_string())),
        }
    }

    /// Removes the attribute `key`.
    pub fn remove(&mut self, key: &str) {
        self.attributes.retain(|(k, _)| k != key);
    }

    /// The first child named `name`.
    pub fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    /// Every child named `name`.
    pub fn all<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }

    /// Appends a child and returns it.
    pub fn push(&mut self, child: Element) -> &mut Element {
        self.children.push(child);
        self.children.last_mut().expect("just pushed")
    }

    /// The element with attributes `pairs`.
    pub fn with(mut self, pairs: &[(&str, &str)]) -> Element {
        for (k, v) in pairs {
            self.set(k, v);
        }
        self
    }
}

/// The root element of `xml`.
pub fn parse(xml: &str) -> Element {
    let mut reader = Reader::from_str(xml);
    let mut stack: Vec<Element> = vec![Element::new("")];
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Eof => break,
            Event::Start(e) => stack.push(element(&e)),
            Event::Empty(e) => {
                let el = element(&e);
                stack.last_mut().expect("a parent").children.push(el);
            }
            Event::End(_) => {
                let done = stack.pop().expect("balanced");
                stack.last_mut().expect("a parent").children.push(done);
            }
            _ => {}
        }
    }
    let mut document = stack.pop().expect("the document");
    assert_eq!(document.children.len(), 1, "one root element");
    document.children.pop().expect("the root")
}

fn element(e: &quick_xml::events::BytesStart) -> Element {
    let name = String::from_utf8(e.name().as_ref().to_vec()).expect("utf-8 name");
    let attributes = e
        .attributes()
        .map(|a| {
            let a = a.expect("attribute");
            let key = String::from_utf8(a.key.as_ref().to_vec()).expect("utf-8 key");
            let value = a.unescape_value().expect("attribute value").into_owned();
            (key, value)
        })
        .collect();
    Element {
        name,
        attributes,
        children: Vec::new(),
        text: None,
    }
}

/// `root` as a document: the XML declaration, the comment `header`, two-space indents; the root's
/// attributes one per line (build-fmu adds generationDateAndTime after generationTool's line).
pub fn write(root: &Element, header: &str) -> String {
    let mut o = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(o, "<!-- {header} -->");
    o.push('<');
    o.push_str(&root.name);
    for (k, v) in &root.attributes {
        let _ = write!(o, "\n  {k}=\"{}\"", escape(v));
    }
    o.push_str(">\n");
    for c in &root.children {
        write_element(c, 1, &mut o);
    }
    let _ = writeln!(o, "</{}>", root.name);
    o
}

fn write_element(e: &Element, depth: usize, o: &mut String) {
    let indent = "  ".repeat(depth);
    let _ = write!(o, "{indent}<{}", e.name);
    for (k, v) in &e.attributes {
        let _ = write!(o, " {k}=\"{}\"", escape(v));
    }
    if let Some(text) = &e.text {
        let _ = writeln!(o, ">{}</{}>", escape(text), e.name);
        return;
    }
    if e.children.is_empty() {
        o.push_str("/>\n");
        return;
    }
    o.push_str(">\n");
    for c in &e.children {
        write_element(c, depth + 1, o);
    }
    let _ = writeln!(o, "{indent}</{}>", e.name);
}

/// An attribute value with XML's special characters escaped.
fn escape(value: &str) -> String {
    let mut s = String::with_capacity(value.len());
    for c in value.chars() {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            '\n' => s.push_str("&#10;"),
            c => s.push(c),
        }
    }
    s
}
