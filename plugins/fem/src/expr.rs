//! Expressions of position for imposed velocities: numbers, `x`, `y`, `pi`, + − * / ^,
//! parentheses and sin, cos, tan, exp, ln, sqrt, abs, tanh. Parsed once, evaluated per node.

/// A parsed expression of (x, y).
#[derive(Clone, Debug)]
pub enum Expression {
    Number(f64),
    X,
    Y,
    Negate(Box<Expression>),
    Binary(char, Box<Expression>, Box<Expression>),
    Call(fn(f64) -> f64, Box<Expression>),
}

impl Expression {
    pub fn parse(text: &str) -> Result<Expression, String> {
        let mut parser = Parser {
            chars: text.chars().filter(|c| !c.is_whitespace()).collect(),
            at: 0,
        };
        let e = parser.sum()?;
        match parser.peek() {
            None => Ok(e),
            Some(c) => Err(format!(
                "unexpected `{c}` at character {} of `{text}`",
                parser.at + 1
            )),
        }
    }

    pub fn eval(&self, x: f64, y: f64) -> f64 {
        match self {
            Expression::Number(v) => *v,
            Expression::X => x,
            Expression::Y => y,
            Expression::Negate(e) => -e.eval(x, y),
            Expression::Binary(op, a, b) => {
                let (a, b) = (a.eval(x, y), b.eval(x, y));
                match op {
                    '+' => a + b,
                    '-' => a - b,
                    '*' => a * b,
                    '/' => a / b,
                    _ => a.powf(b),
                }
            }
            Expression::Call(f, e) => f(e.eval(x, y)),
        }
    }
}

struct Parser {
    chars: Vec<char>,
    at: usize,
}

impl Parser {
    fn peek(&self) -> Option<char> {
        self.chars.get(self.at).copied()
    }

    fn sum(&mut self) -> Result<Expression, String> {
        let mut left = self.product()?;
        while let Some(op @ ('+' | '-')) = self.peek() {
            self.at += 1;
            left = Expression::Binary(op, Box::new(left), Box::new(self.product()?));
        }
        Ok(left)
    }

    fn product(&mut self) -> Result<Expression, String> {
        let mut left = self.unary()?;
        while let Some(op @ ('*' | '/')) = self.peek() {
            self.at += 1;
            left = Expression::Binary(op, Box::new(left), Box::new(self.unary()?));
        }
        Ok(left)
    }

    fn unary(&mut self) -> Result<Expression, String> {
        if self.peek() == Some('-') {
            self.at += 1;
            return Ok(Expression::Negate(Box::new(self.unary()?)));
        }
        let base = self.atom()?;
        if self.peek() == Some('^') {
            self.at += 1;
            // Right-associative, binds tighter than a leading minus: -x^2 = -(x^2).
            return Ok(Expression::Binary(
                '^',
                Box::new(base),
                Box::new(self.unary()?),
            ));
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<Expression, String> {
        let start = self.at;
        match self.peek() {
            Some('(') => {
                self.at += 1;
                let e = self.sum()?;
                if self.peek() != Some(')') {
                    return Err(format!(
                        "missing `)` for the `(` at character {}",
                        start + 1
                    ));
                }
                self.at += 1;
                Ok(e)
            }
            Some(c) if c.is_ascii_digit() || c == '.' => {
                while let Some(c) = self.peek() {
                    let exponent_sign = (c == '-' || c == '+')
                        && matches!(self.chars.get(self.at - 1), Some('e' | 'E'));
                    if c.is_ascii_digit() || c == '.' || c == 'e' || c == 'E' || exponent_sign {
                        self.at += 1;
                    } else {
                        break;
                    }
                }
                let text: String = self.chars[start..self.at].iter().collect();
                text.parse()
                    .map(Expression::Number)
                    .map_err(|_| format!("`{text}` is not a number"))
            }
            Some(c) if c.is_ascii_alphabetic() => {
                while self.peek().is_some_and(|c| c.is_ascii_alphanumeric()) {
                    self.at += 1;
                }
                let name: String = self.chars[start..self.at].iter().collect();
                self.named(&name)
            }
            Some(c) => Err(format!("unexpected `{c}` at character {}", start + 1)),
            None => Err("the expression ends too early".into()),
        }
    }

    fn named(&mut self, name: &str) -> Result<Expression, String> {
        let function: fn(f64) -> f64 = match name {
            "x" => return Ok(Expression::X),
            "y" => return Ok(Expression::Y),
            "pi" => return Ok(Expression::Number(std::f64::consts::PI)),
            "sin" => f64::sin,
            "cos" => f64::cos,
            "tan" => f64::tan,
            "exp" => f64::exp,
            "ln" => f64::ln,
            "sqrt" => f64::sqrt,
            "abs" => f64::abs,
            "tanh" => f64::tanh,
            _ => return Err(format!("unknown name `{name}` (variables: x, y, pi)")),
        };
        if self.peek() != Some('(') {
            return Err(format!("`{name}` needs an argument in parentheses"));
        }
        Ok(Expression::Call(function, Box::new(self.atom()?)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn precedence_and_functions() {
        let e = |t: &str| Expression::parse(t).unwrap().eval(2.0, 0.5);
        assert_eq!(e("1 + 2 * 3"), 7.0);
        assert_eq!(e("-x^2"), -4.0);
        assert_eq!(e("2^3^2"), 512.0);
        assert_eq!(e("4 * 1.5 * y * (1 - y)"), 1.5);
        assert_eq!(e("1e-3 * x / 2"), 1e-3);
        assert!((e("sin(pi * y)") - 1.0).abs() < 1e-15);
        assert_eq!(e("sqrt(abs(-x * 8))"), 4.0);
    }

    #[test]
    fn errors_say_where() {
        for bad in ["1 +", "(x", "x y", "foo(x)", "sin x", "1..2"] {
            assert!(Expression::parse(bad).is_err(), "{bad} parsed");
        }
    }
}
