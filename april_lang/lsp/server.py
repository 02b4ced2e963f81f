"""The protocol side of `april lsp` (pygls): open documents, diagnostics as the text changes,
and the requests hover, completion, signature help, definition and document symbols.

Diagnostics are published at once when a document opens and DEBOUNCE seconds after the last
change (each change restarts the wait), so that a fast typist does not make the server check
every keystroke. Requests are answered from the document's text as it is now.
"""

from __future__ import annotations

import asyncio
from dataclasses import dataclass

from lsprotocol import types as L
from pygls import uris
from pygls.lsp.server import LanguageServer

from april_lang.completion import Analysis, analyze, library
from april_lang.lsp import features

DEBOUNCE = 0.3  # seconds after the last change before the document is checked


@dataclass
class Document:
    """What the server knows of one open document."""

    analysis: Analysis  # of the text last checked
    parsed: Analysis | None = None  # the last analysis whose text parsed (completion falls back on it)
    pending: asyncio.TimerHandle | None = None


class AprilServer(LanguageServer):
    def __init__(self, debounce: float = DEBOUNCE):
        from importlib.metadata import PackageNotFoundError, version

        try:
            own_version = version("april-lang")
        except PackageNotFoundError:
            own_version = "0"
        super().__init__("april-lsp", own_version)
        self.debounce = debounce
        self.documents: dict[str, Document] = {}

    def text(self, uri: str) -> str:
        return self.workspace.get_text_document(uri).source

    def filename(self, uri: str) -> str:
        return uris.to_fs_path(uri) or uri

    def check(self, uri: str) -> None:
        """Check the document's text now and publish what the checker found."""
        doc = self.workspace.get_text_document(uri)
        analysis = analyze(doc.source, self.filename(uri), open_files=self.open_files())
        state = self.documents.get(uri)
        if state is None:
            state = self.documents[uri] = Document(analysis)
        state.analysis, state.pending = analysis, None
        if analysis.parsed:
            state.parsed = analysis
        found = features.diagnostics(analysis)
        self.text_document_publish_diagnostics(
            L.PublishDiagnosticsParams(uri=uri, diagnostics=found, version=doc.version)
        )

    def open_files(self) -> dict[str, str]:
        """The open documents' texts by file path: they stand for the files when modules are read."""
        return {self.filename(uri): self.text(uri) for uri in self.documents}

    def check_later(self, uri: str) -> None:
        state = self.documents.get(uri)
        if state is None:
            self.check(uri)
            return
        if state.pending is not None:
            state.pending.cancel()
        state.pending = asyncio.get_running_loop().call_later(self.debounce, self.check, uri)

    def current(self, uri: str) -> tuple[Analysis, str]:
        """The analysis of the document's text as it is now (checked again if it changed since)."""
        text = self.text(uri)
        state = self.documents.get(uri)
        if state is None or state.analysis.source != text:
            self.check(uri)
            state = self.documents[uri]
        return state.analysis, text

    def best(self, uri: str) -> tuple[Analysis, str]:
        """The analysis to answer from (the current one, or while the text does not parse the
        last one that did: its scopes are still mostly right) and the text as it is now."""
        analysis, text = self.current(uri)
        last_parsed = self.documents[uri].parsed
        if not analysis.parsed and last_parsed is not None:
            analysis = last_parsed
        return analysis, text

    def analyses_for_completion(self, uri: str, offset: int) -> list[Analysis]:
        analysis, text = self.current(uri)
        found = [analysis]
        if not analysis.parsed:
            blanked = features.without_line(text, offset)
            found.append(analyze(blanked, self.filename(uri), open_files=self.open_files()))
            state = self.documents[uri]
            if state.parsed is not None:
                found.append(state.parsed)
        return found

    def offset(self, uri: str, position: L.Position) -> int:
        return self.workspace.get_text_document(uri).offset_at_position(position)


def make_server(debounce: float = DEBOUNCE) -> AprilServer:
    server = AprilServer(debounce)

    @server.feature(L.TEXT_DOCUMENT_DID_OPEN)
    def did_open(ls: AprilServer, params: L.DidOpenTextDocumentParams) -> None:
        ls.documents.pop(params.text_document.uri, None)
        ls.check(params.text_document.uri)

    @server.feature(L.TEXT_DOCUMENT_DID_CHANGE)
    async def did_change(ls: AprilServer, params: L.DidChangeTextDocumentParams) -> None:
        ls.check_later(params.text_document.uri)

    @server.feature(L.TEXT_DOCUMENT_DID_SAVE)
    def did_save(ls: AprilServer, params: L.DidSaveTextDocumentParams) -> None:
        ls.check(params.text_document.uri)

    @server.feature(L.TEXT_DOCUMENT_DID_CLOSE)
    def did_close(ls: AprilServer, params: L.DidCloseTextDocumentParams) -> None:
        state = ls.documents.pop(params.text_document.uri, None)
        if state is not None and state.pending is not None:
            state.pending.cancel()
        ls.text_document_publish_diagnostics(
            L.PublishDiagnosticsParams(uri=params.text_document.uri, diagnostics=[])
        )

    @server.feature(L.TEXT_DOCUMENT_HOVER)
    def hover(ls: AprilServer, params: L.HoverParams) -> L.Hover | None:
        uri = params.text_document.uri
        analysis, text = ls.best(uri)
        return features.hover(analysis, text, ls.offset(uri, params.position), library())

    @server.feature(L.TEXT_DOCUMENT_COMPLETION, L.CompletionOptions(trigger_characters=["."]))
    def completion(ls: AprilServer, params: L.CompletionParams) -> L.CompletionList:
        uri = params.text_document.uri
        offset = ls.offset(uri, params.position)
        return features.completion(ls.analyses_for_completion(uri, offset), ls.text(uri), offset, library())

    @server.feature(L.TEXT_DOCUMENT_SIGNATURE_HELP, L.SignatureHelpOptions(trigger_characters=["(", ","]))
    def signature_help(ls: AprilServer, params: L.SignatureHelpParams) -> L.SignatureHelp | None:
        uri = params.text_document.uri
        analysis, text = ls.best(uri)
        return features.signature_help(analysis, text, ls.offset(uri, params.position), library())

    @server.feature(L.TEXT_DOCUMENT_DEFINITION)
    def definition(ls: AprilServer, params: L.DefinitionParams) -> L.Location | None:
        uri = params.text_document.uri
        analysis, text = ls.best(uri)
        return features.definition(analysis, text, ls.offset(uri, params.position), uri, library())

    @server.feature(L.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
    def document_symbol(ls: AprilServer, params: L.DocumentSymbolParams) -> list[L.DocumentSymbol]:
        uri = params.text_document.uri
        return features.document_symbols(ls.best(uri)[0])

    return server


def serve() -> int:
    """Serve one editor over standard input and output until it says exit."""
    make_server().start_io()
    return 0
