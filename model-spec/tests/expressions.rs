//! The expression language on its own: precedence as one-line facts, exact numbers, error
//! positions, depth limits, and properties (no input panics the parser; printing round-trips).

use model_spec::{BigRational, BinOp, Func, MAX_NESTING, MAX_TERMS, RawExpr, RawKind, parse_expression};
use proptest::prelude::*;

/// The tree as a fully parenthesized prefix form, so that precedence is visible.
fn tree(text: &str) -> String {
    fn go(e: &RawExpr) -> String {
        match &e.kind {
            RawKind::Number(r) if r.is_integer() => r.numer().to_string(),
            RawKind::Number(r) => format!("{}/{}", r.numer(), r.denom()),
            RawKind::Name(n) => n.clone(),
            RawKind::Neg(a) => format!("(- {})", go(a)),
            RawKind::Binary(op, a, b) => format!("({} {} {})", op.symbol(), go(a), go(b)),
            RawKind::Call(f, a) => format!("({} {})", f.name(), go(a)),
        }
    }
    match parse_expression(text) {
        Ok(e) => go(&e),
        Err(e) => panic!("`{text}` does not parse: {e}"),
    }
}

#[test]
fn precedence() {
    assert_eq!(tree("a*b^2"), "(* a (^ b 2))");
    assert_eq!(tree("-x^2"), "(- (^ x 2))");
    assert_eq!(tree("2^3^2"), "(^ 2 (^ 3 2))");
    assert_eq!(tree("a^-b"), "(^ a (- b))");
    assert_eq!(tree("-a*b"), "(* (- a) b)");
    assert_eq!(tree("x.powi(2)"), "(^ x 2)");
    assert_eq!(tree("(a+b).sin()"), "(sin (+ a b))");
    assert_eq!(tree("a - b - c"), "(- (- a b) c)");
    assert_eq!(tree("a/b/c"), "(/ (/ a b) c)");
    assert_eq!(tree("a + b*c"), "(+ a (* b c))");
    assert_eq!(tree("a*-b"), "(* a (- b))");
    assert_eq!(tree("a^-b^c"), "(^ a (- (^ b c)))");
    assert_eq!(tree("--x"), "(- (- x))");
    assert_eq!(tree("+x"), "x");
    assert_eq!(tree("-x.sin()"), "(- (sin x))");
    assert_eq!(tree("theta.cos()"), "(cos theta)");
    assert_eq!(tree("sin(x)^2"), "(^ (sin x) 2)");
    assert_eq!(tree("x.powf(0.5)"), "(^ x 1/2)");
    assert_eq!(tree("x.powi(-1)"), "(^ x (- 1))");
    assert_eq!(tree("2^x.sin()"), "(^ 2 (sin x))");
    assert_eq!(tree("2.0.sqrt()"), "(sqrt 2)");
    assert_eq!(tree("exp(ln(t))"), "(exp (ln t))");
    assert_eq!(tree("c/2*x_dot^2"), "(* (/ c 2) (^ x_dot 2))");
}

#[test]
fn numbers_are_exact() {
    let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
    let number = |text: &str| match parse_expression(text).map(|e| e.kind) {
        Ok(RawKind::Number(r)) => r,
        other => panic!("`{text}` is not a number: {other:?}"),
    };
    assert_eq!(number("0.15"), q(3, 20));
    assert_eq!(number("1e-3"), q(1, 1000));
    assert_eq!(number("2.5E+2"), q(250, 1));
    assert_eq!(number("2"), q(2, 1));
    assert_eq!(number("0.08333333333333333"), q(8333333333333333, 100000000000000000));
}

#[test]
fn spans_point_at_tokens() {
    let e = parse_expression("a + sin(b)").unwrap();
    assert_eq!((e.span.start, e.span.end), (0, 10));
    let RawKind::Binary(BinOp::Add, a, call) = &e.kind else {
        panic!("not a sum: {e:?}");
    };
    assert_eq!((a.span.start, a.span.end), (0, 1));
    assert_eq!((call.span.start, call.span.end), (4, 10));
    let RawKind::Call(Func::Sin, b) = &call.kind else {
        panic!("not a sine: {call:?}");
    };
    assert_eq!((b.span.start, b.span.end), (8, 9));
}

/// Start of the error span and a piece of its message.
fn error(text: &str) -> (usize, String) {
    match parse_expression(text) {
        Ok(e) => panic!("`{text}` parsed as {e}"),
        Err(e) => {
            assert!(!e.help.is_empty(), "no help for `{text}`");
            (e.span.start, e.message)
        }
    }
}

#[test]
fn errors_have_positions() {
    let cases: &[(&str, usize, &str)] = &[
        ("", 0, "empty expression"),
        ("   ", 0, "empty expression"),
        ("(a + b", 0, "unclosed `(`"),
        ("a + b)", 5, "unmatched `)`"),
        ("a + * b", 4, "expected an expression after `+`, found `*`"),
        ("a +", 3, "found the end of the expression"),
        ("a b", 2, "unexpected `b` after a complete expression"),
        ("x ** 2", 2, "`**` is not an operator"),
        ("foo(x)", 0, "unknown function `foo`"),
        ("sin(x, y)", 5, "takes exactly one argument, found 2 arguments"),
        ("sin()", 4, "found no argument"),
        ("sin x", 0, "needs an argument in parentheses"),
        ("x.sin(y)", 6, "`.sin()` takes no arguments"),
        ("x.sin", 2, "needs parentheses"),
        ("x.cosh()", 2, "unknown method `.cosh()`"),
        ("x.powi(y)", 7, "integer exponent"),
        ("x.powi()", 7, "found no argument"),
        ("x.powf(1, 2)", 8, "found 2 arguments"),
        ("2.0_f64", 3, "unexpected `_f64`"),
        ("2x", 1, "unexpected `x` right after the number `2`"),
        (".5", 0, "expected an expression, found `.`"),
        ("a, b", 1, "unexpected `,`"),
        ("a = b", 2, "unexpected character `=`"),
        ("x # y", 2, "unexpected character `#`"),
        ("()", 1, "expected an expression after `(`, found `)`"),
        ("(a b)", 3, "expected an operator or `)`"),
        ("x.", 2, "expected a method name after `.`"),
        ("1e5000", 1, "too large"),
        ("θ", 0, "unexpected character `θ`"),
    ];
    for &(text, at, message) in cases {
        let (start, got) = error(text);
        assert_eq!(start, at, "position for `{text}`: {got}");
        assert!(got.contains(message), "message for `{text}`: {got}");
    }
}

#[test]
fn depth_is_limited_without_overflowing_the_stack() {
    let deep_parens = format!("{}x{}", "(".repeat(100_000), ")".repeat(100_000));
    assert!(error(&deep_parens).1.contains("nested too deeply"));
    let long_sum = vec!["x"; 100_000].join(" + ");
    assert!(error(&long_sum).1.contains("too many terms"));
    let long_product = vec!["x"; 100_000].join(" * ");
    assert!(error(&long_product).1.contains("too many terms"));
    let signs = format!("{}x", "-".repeat(100_000));
    assert!(error(&signs).1.contains("nested too deeply"));
    let powers = vec!["x"; 100_000].join("^");
    assert!(error(&powers).1.contains("nested too deeply"));
    let methods = format!("x{}", ".sin()".repeat(100_000));
    assert!(error(&methods).1.contains("nested too deeply"));
    // Right at the limits is fine; a flat sum is one level however long (a sum of 254 products
    // was "nested too deeply" when every term counted as a level).
    let at_limit = vec!["x"; MAX_TERMS].join(" + ");
    assert!(parse_expression(&at_limit).is_ok());
    let products = vec!["2*k*x^2"; 254].join(" - ");
    assert!(parse_expression(&products).is_ok());
    assert!(
        error(&vec!["x"; MAX_TERMS + 1].join(" + "))
            .1
            .contains("more than 1024")
    );
    let nested = format!("{}x{}", "(".repeat(MAX_NESTING), ")".repeat(MAX_NESTING));
    assert!(parse_expression(&nested).is_ok());
}

#[test]
fn printing() {
    let printed = |text: &str| parse_expression(text).unwrap().to_string();
    assert_eq!(printed("a*b^2"), "a*b^2");
    assert_eq!(printed("(a*b)^2"), "(a*b)^2");
    assert_eq!(printed("(-a)^2"), "(-a)^2");
    assert_eq!(printed("(a^b)^c"), "(a^b)^c");
    assert_eq!(printed("a - (b - c)"), "a - (b - c)");
    assert_eq!(printed("-(a*b)"), "-(a*b)");
    assert_eq!(printed("x.powi(2) + 0.150"), "x^2 + 0.15");
    assert_eq!(printed("a^-b"), "a^-b");
    assert_eq!(printed("(a+b).sin()"), "sin(a + b)");
}

const NOT_NAMES: [&str; 6] = ["sin", "cos", "tan", "exp", "ln", "sqrt"];

fn name() -> impl Strategy<Value = String> {
    "[a-zA-Z_][a-zA-Z0-9_]{0,5}".prop_filter("function names are not names", |n| !NOT_NAMES.contains(&n.as_str()))
}

/// Non-negative decimals, which print exactly and so round-trip as numbers.
fn number() -> impl Strategy<Value = BigRational> {
    (0u64..1_000_000, 0u32..6).prop_map(|(digits, places)| BigRational::new(digits.into(), 10u64.pow(places).into()))
}

fn leaf(kind: RawKind) -> RawExpr {
    RawExpr {
        kind,
        span: Default::default(),
    }
}

fn expression() -> impl Strategy<Value = RawExpr> {
    let atom = prop_oneof![
        number().prop_map(|r| leaf(RawKind::Number(r))),
        name().prop_map(|n| leaf(RawKind::Name(n))),
    ];
    let ops = [BinOp::Add, BinOp::Sub, BinOp::Mul, BinOp::Div, BinOp::Pow];
    atom.prop_recursive(8, 64, 2, move |inner| {
        prop_oneof![
            inner.clone().prop_map(|a| leaf(RawKind::Neg(Box::new(a)))),
            (0..ops.len(), inner.clone(), inner.clone())
                .prop_map(move |(op, a, b)| { leaf(RawKind::Binary(ops[op], Box::new(a), Box::new(b))) }),
            (0..Func::ALL.len(), inner).prop_map(|(f, a)| leaf(RawKind::Call(Func::ALL[f], Box::new(a)))),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,40}") {
        let _ = parse_expression(&text);
    }

    #[test]
    fn expression_like_text_never_panics(text in "[-+*/^().,a-z0-9_eE \\t]{0,60}") {
        if let Err(e) = parse_expression(&text) {
            prop_assert!(e.span.start <= text.len() && e.span.end <= text.len());
            prop_assert!(!e.message.is_empty() && !e.help.is_empty());
        }
    }

    #[test]
    fn printed_expressions_round_trip(e in expression()) {
        let printed = e.to_string();
        let parsed = parse_expression(&printed)
            .map_err(|err| TestCaseError::fail(format!("`{printed}`: {err}")))?;
        prop_assert_eq!(parsed.without_spans(), e.without_spans(), "printed as `{}`", printed);
        // Spans of the parsed tree stay inside the text.
        prop_assert!(parsed.span.end <= printed.len());
    }
}
