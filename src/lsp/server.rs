//! The server's loop: the documents the editor has open, the requests and
//! notifications it sends, and the diagnostics published back.

use super::analysis::Analysis;
use super::{completion, diagnostics, edits, hover, navigate, uri};
use crate::pipeline::Pipeline;
use lsp_server::{Connection, ErrorCode, Message, Notification, Request, Response};
use lsp_types::notification::{
    DidChangeTextDocument, DidCloseTextDocument, DidOpenTextDocument, DidSaveTextDocument,
    Notification as _, PublishDiagnostics,
};
use lsp_types::request::{
    CodeActionRequest, Completion, DocumentSymbolRequest, Formatting, GotoDefinition, HoverRequest,
    References, Request as _,
};
use lsp_types::*;
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// One open document.
struct Document {
    uri: Uri,
    version: i32,
    analysis: Analysis,
}

/// Runs the server on stdin and stdout until the client says `exit`.
pub fn run() -> Result<(), String> {
    let (connection, io_threads) = Connection::stdio();
    let capabilities = ServerCapabilities {
        text_document_sync: Some(TextDocumentSyncCapability::Options(
            TextDocumentSyncOptions {
                open_close: Some(true),
                change: Some(TextDocumentSyncKind::FULL),
                save: Some(TextDocumentSyncSaveOptions::SaveOptions(SaveOptions {
                    include_text: Some(false),
                })),
                ..Default::default()
            },
        )),
        completion_provider: Some(CompletionOptions {
            trigger_characters: Some(vec![" ".into(), ".".into()]),
            ..Default::default()
        }),
        hover_provider: Some(HoverProviderCapability::Simple(true)),
        definition_provider: Some(OneOf::Left(true)),
        references_provider: Some(OneOf::Left(true)),
        document_symbol_provider: Some(OneOf::Left(true)),
        document_formatting_provider: Some(OneOf::Left(true)),
        code_action_provider: Some(CodeActionProviderCapability::Options(CodeActionOptions {
            code_action_kinds: Some(vec![CodeActionKind::QUICKFIX]),
            ..Default::default()
        })),
        position_encoding: Some(PositionEncodingKind::UTF16),
        ..Default::default()
    };
    let init = serde_json::json!({
        "capabilities": capabilities,
        "serverInfo": { "name": "ekonte", "version": env!("CARGO_PKG_VERSION") },
    });
    let (id, _params) = connection
        .initialize_start()
        .map_err(|e| format!("the client did not initialise: {e}"))?;
    connection
        .initialize_finish(id, init)
        .map_err(|e| format!("the client did not initialise: {e}"))?;
    let mut server = Server {
        connection,
        documents: HashMap::new(),
        pipeline: Arc::new(Mutex::new(Pipeline::new(
            crate::synth::library::default_cache(),
        ))),
        versions: Arc::new(Mutex::new(HashMap::new())),
    };
    server.serve()?;
    // The writer thread ends when the last sender is dropped.
    drop(server);
    io_threads
        .join()
        .map_err(|e| format!("reading or writing stdio failed: {e}"))
}

struct Server {
    connection: Connection,
    documents: HashMap<String, Document>,
    /// The later stages, kept between saves (the library stays fitted).
    pipeline: Arc<Mutex<Pipeline>>,
    /// The current version of every open document, for the save thread to
    /// drop results that a later change made stale.
    versions: Arc<Mutex<HashMap<String, i32>>>,
}

impl Server {
    fn serve(&mut self) -> Result<(), String> {
        let receiver = self.connection.receiver.clone();
        for message in &receiver {
            match message {
                Message::Request(request) => {
                    if self
                        .connection
                        .handle_shutdown(&request)
                        .map_err(|e| e.to_string())?
                    {
                        return Ok(());
                    }
                    let response = self.request(request);
                    self.send(Message::Response(response));
                }
                Message::Notification(n) => self.notification(n),
                Message::Response(_) => {}
            }
        }
        Ok(())
    }

    fn send(&self, message: Message) {
        // The client is gone when sending fails; the loop ends on its own.
        let _ = self.connection.sender.send(message);
    }

    fn request(&mut self, request: Request) -> Response {
        let id = request.id.clone();
        let result = match request.method.as_str() {
            Completion::METHOD => self.with::<Completion, _>(request, |a, p| {
                Some(CompletionResponse::Array(completion::complete(
                    a,
                    p.text_document_position.position,
                )))
            }),
            HoverRequest::METHOD => self.with::<HoverRequest, _>(request, |a, p| {
                hover::hover(a, p.text_document_position_params.position)
            }),
            GotoDefinition::METHOD => self.with::<GotoDefinition, _>(request, |a, p| {
                let found = navigate::definition(a, p.text_document_position_params.position);
                Some(GotoDefinitionResponse::Array(found))
            }),
            References::METHOD => self.with::<References, _>(request, |a, p| {
                Some(navigate::references(
                    a,
                    p.text_document_position.position,
                    p.context.include_declaration,
                ))
            }),
            DocumentSymbolRequest::METHOD => self
                .with::<DocumentSymbolRequest, _>(request, |a, _| {
                    Some(DocumentSymbolResponse::Nested(navigate::symbols(a)))
                }),
            Formatting::METHOD => self.with::<Formatting, _>(request, |a, _| edits::format(a)),
            CodeActionRequest::METHOD => {
                let uris = self.uris();
                self.with::<CodeActionRequest, _>(request, |a, p| {
                    let uri = uris.get(p.text_document.uri.as_str())?;
                    Some(edits::quick_fixes(a, uri, &p.context.diagnostics))
                })
            }
            other => Err((ErrorCode::MethodNotFound, format!("no method `{other}`"))),
        };
        match result {
            Ok(value) => Response::new_ok(id, value),
            Err((code, message)) => Response::new_err(id, code as i32, message),
        }
    }

    fn uris(&self) -> HashMap<String, Uri> {
        self.documents
            .iter()
            .map(|(k, d)| (k.clone(), d.uri.clone()))
            .collect()
    }

    /// Answers a request on an open document with `answer`.
    fn with<R, T>(
        &self,
        request: Request,
        answer: impl FnOnce(&Analysis, R::Params) -> Option<T>,
    ) -> Result<serde_json::Value, (ErrorCode, String)>
    where
        R: lsp_types::request::Request,
        R::Params: HasDocument,
        T: serde::Serialize,
    {
        let params: R::Params = serde_json::from_value(request.params)
            .map_err(|e| (ErrorCode::InvalidParams, e.to_string()))?;
        let key = params.document().as_str().to_string();
        let Some(doc) = self.documents.get(&key) else {
            return Ok(serde_json::Value::Null);
        };
        let value = answer(&doc.analysis, params);
        serde_json::to_value(value).map_err(|e| (ErrorCode::InternalError, e.to_string()))
    }

    fn notification(&mut self, n: Notification) {
        match n.method.as_str() {
            DidOpenTextDocument::METHOD => {
                if let Ok(p) = serde_json::from_value::<DidOpenTextDocumentParams>(n.params) {
                    let d = p.text_document;
                    self.update(d.uri, d.version, d.text);
                }
            }
            DidChangeTextDocument::METHOD => {
                if let Ok(p) = serde_json::from_value::<DidChangeTextDocumentParams>(n.params) {
                    // Full sync: the last change holds the whole text.
                    if let Some(change) = p.content_changes.into_iter().last() {
                        self.update(p.text_document.uri, p.text_document.version, change.text);
                    }
                }
            }
            DidSaveTextDocument::METHOD => {
                if let Ok(p) = serde_json::from_value::<DidSaveTextDocumentParams>(n.params) {
                    self.saved(&p.text_document.uri);
                }
            }
            DidCloseTextDocument::METHOD => {
                if let Ok(p) = serde_json::from_value::<DidCloseTextDocumentParams>(n.params) {
                    let key = p.text_document.uri.as_str().to_string();
                    self.documents.remove(&key);
                    lock(&self.versions).remove(&key);
                    self.publish(p.text_document.uri, Vec::new(), None);
                }
            }
            _ => {}
        }
    }

    /// Analyses the new text of a document and publishes its diagnostics.
    fn update(&mut self, uri: Uri, version: i32, text: String) {
        let path = document_path(&uri);
        let key = uri.as_str().to_string();
        let previous = self.documents.get(&key).map(|d| &d.analysis);
        let analysis = Analysis::new(&path, &text, previous);
        let diags = diagnostics::to_lsp(&analysis, &analysis.diagnostics);
        lock(&self.versions).insert(key.clone(), version);
        self.publish(uri.clone(), diags, Some(version));
        self.documents.insert(
            key,
            Document {
                uri,
                version,
                analysis,
            },
        );
    }

    /// After a save, runs the later stages (lifting, synthesis) on a
    /// storyboard that checks clean, on a thread of its own, and publishes
    /// their warnings with the checker's, unless the document changed since.
    fn saved(&mut self, uri: &Uri) {
        let key = uri.as_str().to_string();
        let Some(doc) = self.documents.get(&key) else {
            return;
        };
        if doc.analysis.board.is_none() {
            return;
        }
        let version = doc.version;
        let uri = uri.clone();
        let text = doc.analysis.text().to_string();
        let sender = self.connection.sender.clone();
        let pipeline = self.pipeline.clone();
        let versions = self.versions.clone();
        std::thread::spawn(move || {
            let path = document_path(&uri);
            let mut analysis = Analysis::new(&path, &text, None);
            let Some(board) = analysis.board.clone() else {
                return;
            };
            let later = match lock(&pipeline).compile(&board, &mut analysis.sources) {
                Ok(w) => w.warnings,
                Err(d) => d,
            };
            // The library's files (clips) may have been added to the sources.
            analysis.refresh_lines();
            let mut all = analysis.diagnostics.clone();
            all.extend(later);
            let diags = diagnostics::to_lsp(&analysis, &all);
            if lock(&versions).get(&key) == Some(&version) {
                let _ = sender.send(publish_message(uri, diags, Some(version)));
            }
        });
    }

    fn publish(&self, uri: Uri, diagnostics: Vec<Diagnostic>, version: Option<i32>) {
        self.send(publish_message(uri, diagnostics, version));
    }
}

fn publish_message(uri: Uri, diagnostics: Vec<Diagnostic>, version: Option<i32>) -> Message {
    let params = PublishDiagnosticsParams {
        uri,
        diagnostics,
        version,
    };
    Message::Notification(Notification::new(
        PublishDiagnostics::METHOD.to_string(),
        params,
    ))
}

/// The path a document is checked as: its file, or for an unsaved buffer a
/// name in the current folder (includes are then looked up there).
fn document_path(uri: &Uri) -> PathBuf {
    uri::to_path(uri).unwrap_or_else(|| PathBuf::from("untitled.ekonte"))
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// Request parameters that name a document.
trait HasDocument {
    fn document(&self) -> &Uri;
}

macro_rules! has_document {
    ($($t:ty => |$p:ident| $e:expr),* $(,)?) => {
        $(impl HasDocument for $t {
            fn document(&self) -> &Uri {
                let $p = self;
                $e
            }
        })*
    };
}

has_document! {
    CompletionParams => |p| &p.text_document_position.text_document.uri,
    HoverParams => |p| &p.text_document_position_params.text_document.uri,
    GotoDefinitionParams => |p| &p.text_document_position_params.text_document.uri,
    ReferenceParams => |p| &p.text_document_position.text_document.uri,
    DocumentSymbolParams => |p| &p.text_document.uri,
    DocumentFormattingParams => |p| &p.text_document.uri,
    CodeActionParams => |p| &p.text_document.uri,
}
